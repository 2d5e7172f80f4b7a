<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ImsScenario" guid="{9bc2e235-27d8-886f-caa5-6465c580c02d}" description="Reference trajectories and external loads of the three cases of the constrained ARC IMS study" author="The ims-fmu authors" version="0.1.0" copyright="Copyright (c) 2026 The ims-fmu authors" license="MIT" generationTool="ims-fmu fmu-build 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ImsScenario" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the simulation continues, but something needs attention"/>
    <Category name="logStatusError" description="Errors: a call failed and says why"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure; the instance cannot be used any more"/>
    <Category name="logCalls" description="Debug trace of every FMI function call"/>
    <Category name="logEvents" description="Debug messages of the model: samples, solver statistics, parameter summaries"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="7" stepSize="0.005"/>
  <ModelVariables>
    <ScalarVariable name="case" valueReference="0" description="Which of the paper's cases: 1 = load step and forth-and-back move (C1 vs C2), 2 = velocity jumps with dithers (C1 vs C3), 3 = point-to-point move above the velocity limit (C1 vs C3)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_d" valueReference="1" description="Desired piston position x_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x_d_dot" valueReference="2" description="Time derivative of x_d (zero across the dither jumps of case 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="F_ext" valueReference="3" description="External force on the piston, positive in +x (extension); a load resisting extension is negative" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
