<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ImsPlant" guid="{039bc6e2-71a4-796b-da09-5655dc2f4281}" description="Nonlinear hydraulic cylinder driven by two 3/3 proportional valves (independent metering)" author="The ims-fmu authors" version="0.2.0" copyright="Copyright (c) 2026 The ims-fmu authors" license="MIT" generationTool="ims-fmu fmu-build 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="ImsPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="ImsPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="0.00001"/>
      <DisplayUnit name="MPa" factor="0.000001"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="60000"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3/(s.Pa0.5)"/>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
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
    <ScalarVariable name="u_v1" valueReference="0" description="Spool command of valve 1 (head side), normalized; &gt; 0 connects chamber 1 to supply, &lt; 0 to tank; saturated to [-1, 1]; eq. (3)" causality="input" variability="continuous">
      <Real unit="1" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_v2" valueReference="1" description="Spool command of valve 2 (rod side), normalized; &gt; 0 connects chamber 2 to supply, &lt; 0 to tank; saturated to [-1, 1]; eq. (3)" causality="input" variability="continuous">
      <Real unit="1" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_ext" valueReference="2" description="External force on the piston in +x (a load resisting extension is negative); F of eq. (1)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="3" description="Piston position, 0 = fully retracted; x_L of eq. (1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" nominal="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="x_dot" valueReference="4" description="Piston velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="1" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="P1" valueReference="5" description="Head-side chamber pressure, absolute; eq. (2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar" nominal="20000000"/>
    </ScalarVariable>
    <ScalarVariable name="P2" valueReference="6" description="Rod-side chamber pressure, absolute; eq. (2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar" nominal="20000000"/>
    </ScalarVariable>
    <ScalarVariable name="x_ddot" valueReference="7" description="Piston acceleration at the current state and inputs; eq. (1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="Q1" valueReference="8" description="Flow into chamber 1 through valve 1 (signed); eq. (3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="Q2" valueReference="9" description="Flow into chamber 2 through valve 2 (signed); eq. (3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="10" description="Moving mass; eq. (1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="1000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="b" valueReference="11" description="Viscous friction coefficient; eq. (1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="100000000" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="A1" valueReference="12" description="Piston area, head side (bore 90 mm); eqs. (1)-(2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.000001" max="1" start="0.006361725123519331"/>
    </ScalarVariable>
    <ScalarVariable name="A2" valueReference="13" description="Annulus area, rod side (rod 64.8 mm); must be smaller than A1; eqs. (1)-(2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.000001" max="1" start="0.0030638068194869107"/>
    </ScalarVariable>
    <ScalarVariable name="beta_e" valueReference="14" description="Effective bulk modulus of the oil; eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="10000000" max="100000000000" start="1000000000"/>
    </ScalarVariable>
    <ScalarVariable name="kv1" valueReference="15" description="Flow gain of valve 1 (head side): Q1 = kv1*u_v1*sqrt(dP1); eq. (3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa0.5)" min="0.0000000001" max="0.001" start="0.00000178"/>
    </ScalarVariable>
    <ScalarVariable name="kv2" valueReference="16" description="Flow gain of valve 2 (rod side): Q2 = kv2*u_v2*sqrt(dP2); eq. (3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa0.5)" min="0.0000000001" max="0.001" start="0.00000178"/>
    </ScalarVariable>
    <ScalarVariable name="V01" valueReference="17" description="Dead volume of chamber 1 (hoses) at x = 0; eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="0.00000001" max="1" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="V02" valueReference="18" description="Dead volume of chamber 2 (hoses) at x = x_max; eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="0.00000001" max="1" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="x_max" valueReference="19" description="Stroke; end stops at 0 and x_max; eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="100" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="Ps" valueReference="20" description="Supply pressure, absolute; must exceed Pt; eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="100000" max="100000000" start="20000000"/>
    </ScalarVariable>
    <ScalarVariable name="Pt" valueReference="21" description="Tank pressure, absolute; eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="0" max="100000000" start="300000"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="22" description="Initial piston position; must lie in [0, x_max]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-100" max="100" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P2_0" valueReference="23" description="Initial rod-side pressure, absolute" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="0" max="100000000" start="2000000"/>
    </ScalarVariable>
    <ScalarVariable name="tau_spool" valueReference="24" description="Time constant of a first-order spool lag; 0 = static valve as in the paper" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_cr" valueReference="25" description="Orifice regularization pressure (a difference): below |dP| ~ p_cr the flow law turns linear, so it stays smooth at dP = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="1" max="10000000" start="100000"/>
    </ScalarVariable>
    <ScalarVariable name="p_min" valueReference="26" description="Cavitation floor, absolute: chamber pressures do not fall below it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="0" max="10000000" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="p_band" valueReference="27" description="Width (a difference) of the smooth barrier above p_min in which falling pressures are slowed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="1" max="10000000" start="100000"/>
    </ScalarVariable>
    <ScalarVariable name="V_min" valueReference="28" description="Smallest chamber volume the model allows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="0.0000000001" max="1" start="0.00001"/>
    </ScalarVariable>
    <ScalarVariable name="k_stop" valueReference="29" description="End-stop spring stiffness beyond [0, x_max]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="1" max="10000000000000" start="1000000000"/>
    </ScalarVariable>
    <ScalarVariable name="c_stop" valueReference="30" description="End-stop damping at full engagement" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="10000000000" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="d_stop" valueReference="31" description="Penetration over which the end-stop damping ramps in" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.000000001" max="1" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="tolerance" valueReference="32" description="Tolerance of the error-controlled integrator inside each step (relative; absolute scaled by x_max, 1 m/s and Ps). The master's setupExperiment tolerance is not used, so a master's loose default cannot degrade the plant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.00000000000001" max="0.001" start="0.00000000001"/>
    </ScalarVariable>
    <ScalarVariable name="solver_steps" valueReference="33" description="Accepted internal integrator steps since the start" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver_rejected" valueReference="34" description="Rejected internal integrator steps since the start" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="rhs_evals" valueReference="35" description="Right-hand-side evaluations since the start" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="init_equilibrium" valueReference="36" description="Start at rest in static equilibrium with the initial F_ext: P2 = P2_0 and P1 = (P2_0*A2 - F_ext)/A1; otherwise P1 = P2 = P2_0" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="F_ext_max" valueReference="37" description="Plausibility bound of the external force: an F_ext with |F_ext| &gt; F_ext_max is refused (fmi2Discard, the previous value is kept), as are NaN and infinite inputs" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1" max="1000000000" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="F_c" valueReference="38" description="Coulomb friction force of the piston and rod seals, smooth: -F_c*tanh(x_dot/v_c) in eq. (1); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" max="10000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_c" valueReference="39" description="Velocity over which the Coulomb friction builds up (the tanh scale of F_c)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0000001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="overlap" valueReference="40" description="Spool overlap of both valves as a fraction of the spool stroke: no flow while |u| &lt;= overlap; the full stroke still gives the rated flow" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="0.49" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="C_leak" valueReference="41" description="Internal leakage across the piston from chamber 1 to chamber 2, C_leak*(P1 - P2); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa)" min="0" max="0.000000001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="s1" valueReference="42" description="Spool position of valve 1, a state when tau_spool &gt; 0. With tau_spool = 0 (static valve) the valve follows u_v1: co-simulation reports the saturated command, model exchange an inert state (derivative 0) the equations do not use" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="s2" valueReference="43" description="Spool position of valve 2, as s1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="der_P1" valueReference="44" description="Time derivative of P1 at the current state and inputs; eq. (2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa/s" derivative="6"/>
    </ScalarVariable>
    <ScalarVariable name="der_P2" valueReference="45" description="Time derivative of P2 at the current state and inputs; eq. (2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa/s" derivative="7"/>
    </ScalarVariable>
    <ScalarVariable name="der_s1" valueReference="46" description="Time derivative of s1: (u_v1 - s1)/tau_spool, 0 when tau_spool = 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="43"/>
    </ScalarVariable>
    <ScalarVariable name="der_s2" valueReference="47" description="Time derivative of s2: (u_v2 - s2)/tau_spool, 0 when tau_spool = 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="44"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="4 5 6 7 43 44"/>
      <Unknown index="5" dependencies="4 5 6 7 43 44"/>
      <Unknown index="6" dependencies="4 5 6 7 43 44"/>
      <Unknown index="7" dependencies="4 5 6 7 43 44"/>
      <Unknown index="8" dependencies="3 4 5 6 7 43 44"/>
      <Unknown index="9" dependencies="1 4 5 6 7 43 44"/>
      <Unknown index="10" dependencies="2 4 5 6 7 43 44"/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="43" dependencies="4 5 6 7 43 44"/>
      <Unknown index="44" dependencies="4 5 6 7 43 44"/>
      <Unknown index="45" dependencies="1 4 5 6 7 43 44"/>
      <Unknown index="46" dependencies="2 4 5 6 7 43 44"/>
      <Unknown index="47" dependencies="1 4 5 6 7 43 44"/>
      <Unknown index="48" dependencies="2 4 5 6 7 43 44"/>
    </Outputs>
    <Derivatives>
      <Unknown index="5"/>
      <Unknown index="8"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
