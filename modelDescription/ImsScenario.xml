<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ImsScenario" guid="{10f27aad-381a-cec9-594c-652c4e541e6c}" description="Reference trajectories and external loads of the three cases of the constrained ARC IMS study" author="The ims-fmu authors" version="0.2.0" copyright="Copyright (c) 2026 The ims-fmu authors" license="MIT" generationTool="ims-fmu fmu-build 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="ImsScenario" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the simulation continues, but something needs attention"/>
    <Category name="logStatusError" description="Errors: a call failed and says why"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure; the instance cannot be used any more"/>
    <Category name="logCalls" description="Debug trace of every FMI function call"/>
    <Category name="logEvents" description="Debug messages of the model: samples, solver statistics, parameter summaries"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.005"/>
  <ModelVariables>
    <ScalarVariable name="case" valueReference="0" description="Which case: the paper's 1 = load step and forth-and-back move (C1 vs C2), 2 = velocity jumps with dithers (C1 vs C3), 3 = point-to-point move above the velocity limit (C1 vs C3); 4 = your own trapezoidal move x_start -&gt; x_end from t_start (v_move, a_move) with the load F_load from t_load" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="4" start="1"/>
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
    <ScalarVariable name="x_start" valueReference="4" description="Case 4: start position of the move (and x_d before it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="x_end" valueReference="5" description="Case 4: end position of the move (x_d after it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="t_start" valueReference="6" description="Case 4: time the move starts" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="v_move" valueReference="7" description="Case 4: cruise speed of the move (the move is triangular when too short to reach it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.000001" max="100" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="a_move" valueReference="8" description="Case 4: acceleration and deceleration of the move" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.000001" max="10000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="F_load" valueReference="9" description="Case 4: external load F_ext from t_load on, positive in +x (a load resisting extension is negative); 0 before" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-1000000000" max="1000000000" start="-10000"/>
    </ScalarVariable>
    <ScalarVariable name="t_load" valueReference="10" description="Case 4: time the load F_load is applied" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load" valueReference="11" description="External load in place of the case's: 1 = the case's own (case 4: F_load from t_load); 2 = F_load from t_load on, 0 before, on any case's trajectory; 3 = F_load*sin(2*pi*load_frequency*(t - t_load)) from t_load on, 0 before (a load that changes sign mid-stroke)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="load_frequency" valueReference="12" description="Frequency of the sine load (load = 3), in Hz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="1000" start="0.4"/>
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
