<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ImsControllerClocked" instantiationToken="{889f4407-c2cf-f144-2c68-d1919ff07346}" description="Constrained adaptive robust motion controller of a hydraulic independent metering system (two 3/3 valves)" author="The ims-fmu authors" version="0.2.0" copyright="Copyright (c) 2026 The ims-fmu authors" license="MIT" generationTool="ims-fmu fmu-build 0.2.0" variableNamingConvention="flat">
  <ScheduledExecution modelIdentifier="ImsControllerClocked" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m3/(s.Pa0.5)"/>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m3/(s.N)">
      <BaseUnit kg="-1" m="2" s="1"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="m/(s.N)">
      <BaseUnit kg="-1" s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/m2">
      <BaseUnit m="-2"/>
    </Unit>
    <Unit name="1/(Pa.m)">
      <BaseUnit kg="-1" s="2"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="Pa [bar]" unit="Pa" displayUnit="bar"/>
    <Float64Type name="1" unit="1"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="m3" unit="m3"/>
    <Float64Type name="m3/(s.Pa0.5)" unit="m3/(s.Pa0.5)"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="N.s/m" unit="N.s/m"/>
    <Float64Type name="m3/(s.N)" unit="m3/(s.N)"/>
    <Float64Type name="m3/(s.Pa)" unit="m3/(s.Pa)"/>
    <Float64Type name="m/(s.N)" unit="m/(s.N)"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="1/m2" unit="1/m2"/>
    <Float64Type name="1/(Pa.m)" unit="1/(Pa.m)"/>
    <Float64Type name="Pa/s" unit="Pa/s"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="m/s3" unit="m/s3"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the simulation continues, but something needs attention"/>
    <Category name="logStatusError" description="Errors: a call failed and says why"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure; the instance cannot be used any more"/>
    <Category name="logCalls" description="Debug trace of every FMI function call"/>
    <Category name="logEvents" description="Debug messages of the model: samples, solver statistics, parameter summaries"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.005"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Clock name="sample" valueReference="1000001" description="The controller's sample clock: each tick computes one control update from the inputs set before it" causality="input" variability="discrete" intervalVariability="constant" intervalDecimal="0.005" priority="0"/>
    <Float64 name="x" valueReference="0" description="Measured piston position x1 (0 = fully retracted)" causality="input" variability="discrete" clocks="1000001" declaredType="m" start="0.1"/>
    <Float64 name="x_dot" valueReference="1" description="Measured piston velocity x2" causality="input" variability="discrete" clocks="1000001" declaredType="m/s" start="0"/>
    <Float64 name="P1" valueReference="2" description="Measured head-side chamber pressure x3, absolute" causality="input" variability="discrete" clocks="1000001" declaredType="Pa [bar]" start="2000000"/>
    <Float64 name="P2" valueReference="3" description="Measured rod-side chamber pressure x4, absolute" causality="input" variability="discrete" clocks="1000001" declaredType="Pa [bar]" start="2000000"/>
    <Float64 name="x_d" valueReference="4" description="Operator reference: a position (reference_mode = 1; held, quantized or noisy values are handled, see ref_w) or a velocity command in m/s (reference_mode = 2)" causality="input" variability="discrete" clocks="1000001" declaredType="m" start="0.1"/>
    <Float64 name="u_v1" valueReference="5" description="Valve 1 (head side) spool command in [-1, 1]; &gt; 0 connects chamber 1 to supply; eq. (36)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="1"/>
    <Float64 name="u_v2" valueReference="6" description="Valve 2 (rod side) spool command in [-1, 1]; &gt; 0 connects chamber 2 to supply; eq. (36)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="1"/>
    <Float64 name="x_r" valueReference="7" description="Planned (constrained) position; eq. (7)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="m"/>
    <Float64 name="x_r_dot" valueReference="8" description="Planned velocity; eq. (7)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="m/s"/>
    <Float64 name="x_r_ddot" valueReference="9" description="Planned acceleration over the coming sample; eq. (18)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="m/s2"/>
    <Float64 name="F_hat" valueReference="10" description="Load estimate theta3_hat/theta1_hat (the paper's Fig. 5)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="N"/>
    <Float64 name="z1" valueReference="11" description="Position error x - x_r; eq. (20)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="m"/>
    <Float64 name="z2" valueReference="12" description="Velocity error x_dot - x_2eq; eq. (20)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="m/s"/>
    <Float64 name="z3" valueReference="13" description="Force error F_L - F_Ld; eq. (26)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="N"/>
    <Float64 name="F_Ld" valueReference="14" description="Desired hydraulic force; eq. (23)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="N"/>
    <Float64 name="P2_d" valueReference="15" description="Desired rod-side pressure, absolute; eq. (31), corrected" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="Pa [bar]"/>
    <Float64 name="e_p2" valueReference="16" description="Pressure error P2 - P2_d (a difference); eq. (32)" causality="output" variability="discrete" initial="calculated" clocks="1000001" declaredType="Pa [bar]"/>
    <Float64 name="theta_hat" valueReference="17" description="Estimate of [theta1 = 1/m, theta2 = b/m, theta3 = F_n/m (load over mass), theta4 = beta_e, theta5 = beta_e*Q1 deviation, theta6 = beta_e*Q2 deviation]; eq. (19) (units of the elements: 1/kg, 1/s, m/s2, Pa, Pa.m3/s, Pa.m3/s)" causality="output" variability="discrete" initial="calculated" clocks="1000001">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="theta_p_hat" valueReference="23" description="Estimate of the pressure loop's [theta_p1 = beta_e, theta_p2 = beta_e*Q_v2 deviation]; eq. (35) (units of the elements: Pa, Pa.m3/s)" causality="output" variability="discrete" initial="calculated" clocks="1000001">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="T_s" valueReference="25" description="Sampling time T of the control law; updates happen at t0 + k*T_s; eq. (7)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0001" max="0.1" start="0.005"/>
    <Float64 name="v_min" valueReference="26" description="Lower velocity constraint of the planner; eq. (37)" causality="parameter" variability="tunable" initial="exact" declaredType="m/s" min="-10" max="-0.000001" start="-0.5"/>
    <Float64 name="v_max" valueReference="27" description="Upper velocity constraint of the planner; eq. (37)" causality="parameter" variability="tunable" initial="exact" declaredType="m/s" min="0.000001" max="10" start="0.5"/>
    <Float64 name="a_min" valueReference="28" description="Lower acceleration constraint of the planner; eq. (37)" causality="parameter" variability="tunable" initial="exact" declaredType="m/s2" min="-100" max="-0.000001" start="-1"/>
    <Float64 name="a_max" valueReference="29" description="Upper acceleration constraint of the planner; eq. (37)" causality="parameter" variability="tunable" initial="exact" declaredType="m/s2" min="0.000001" max="100" start="1"/>
    <Float64 name="ff_guard" valueReference="30" description="Planner feedforward guard: the reference acceleration fed forward is clamped to (1 - ff_guard) times the limits; eq. (18)" causality="parameter" variability="fixed" initial="exact" declaredType="1" min="0" max="0.5" start="0.03"/>
    <Float64 name="A1" valueReference="31" description="Head-side piston area the controller assumes; eq. (21)" causality="parameter" variability="fixed" initial="exact" declaredType="m2" min="0.00001" max="1" start="0.006361725123519331"/>
    <Float64 name="A2" valueReference="32" description="Rod-side annulus area the controller assumes (&lt; A1); eq. (21)" causality="parameter" variability="fixed" initial="exact" declaredType="m2" min="0.00001" max="1" start="0.0030638068194869107"/>
    <Float64 name="V01" valueReference="33" description="Dead volume of chamber 1 at x = 0; eq. (2)" causality="parameter" variability="fixed" initial="exact" declaredType="m3" min="0.000001" max="1" start="0.0005"/>
    <Float64 name="V02" valueReference="34" description="Dead volume of chamber 2 at x = x_max; eq. (2)" causality="parameter" variability="fixed" initial="exact" declaredType="m3" min="0.000001" max="1" start="0.0005"/>
    <Float64 name="x_max" valueReference="35" description="Stroke; eq. (2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.001" max="10" start="0.6"/>
    <Float64 name="Ps" valueReference="36" description="Supply pressure, absolute; eq. (4)" causality="parameter" variability="fixed" initial="exact" declaredType="Pa [bar]" min="100000" max="100000000" start="20000000"/>
    <Float64 name="Pt" valueReference="37" description="Tank pressure, absolute (&lt; Ps); eq. (4)" causality="parameter" variability="fixed" initial="exact" declaredType="Pa [bar]" min="0" max="10000000" start="300000"/>
    <Float64 name="kv1" valueReference="38" description="Flow gain of valve 1 (head side) used to invert its orifice law; eqs. (3), (36)" causality="parameter" variability="fixed" initial="exact" declaredType="m3/(s.Pa0.5)" min="0.000000001" max="0.001" start="0.00000178"/>
    <Float64 name="kv2" valueReference="39" description="Flow gain of valve 2 (rod side) used to invert its orifice law; eqs. (3), (36)" causality="parameter" variability="fixed" initial="exact" declaredType="m3/(s.Pa0.5)" min="0.000000001" max="0.001" start="0.00000178"/>
    <Float64 name="P_eps" valueReference="40" description="Minimum working pressure kept in chamber 1 by valve 2, absolute; eq. (31)" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="100000" max="100000000" start="1500000"/>
    <Float64 name="dP_min" valueReference="41" description="Floor of the pressure drop (a difference) under the square root of the valve inversion; eq. (36)" causality="parameter" variability="fixed" initial="exact" declaredType="Pa [bar]" min="1000" max="10000000" start="200000"/>
    <Float64 name="P_margin" valueReference="42" description="Margin (a difference): measured absolute pressures outside [-P_margin, Ps + P_margin] are implausible: both valves close and the step returns fmi2Warning" causality="parameter" variability="fixed" initial="exact" declaredType="Pa [bar]" min="0" max="100000000" start="5000000"/>
    <Float64 name="k1" valueReference="43" description="Position-error gain; eq. (20)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="25"/>
    <Float64 name="k2" valueReference="44" description="Velocity-error gain, F_Lds1 = -k2*z2/theta1_min; eq. (23)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="20"/>
    <Float64 name="ks2" valueReference="45" description="Linear robust gain of F_Lds2 = -ks2*z2; eq. (24)" causality="parameter" variability="tunable" initial="exact" declaredType="N.s/m" min="0" max="1000000" start="0"/>
    <Float64 name="k3" valueReference="46" description="Force-error gain; eq. (27)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="14"/>
    <Float64 name="ks3" valueReference="47" description="Linear robust gain of Q_v1ds2 = -ks3*z3; eq. (28)" causality="parameter" variability="tunable" initial="exact" declaredType="m3/(s.N)" min="0" max="0.001" start="0"/>
    <Float64 name="kp2" valueReference="48" description="Pressure-error gain of valve 2; eq. (33)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="20"/>
    <Float64 name="ksp2" valueReference="49" description="Linear robust gain of Q_v2ds2; eq. (34)" causality="parameter" variability="tunable" initial="exact" declaredType="m3/(s.Pa)" min="0" max="0.000001" start="0"/>
    <Float64 name="w3" valueReference="50" description="Weight of phi3*z3 in tau3 = tau2 + w3*phi3*z3 (printed structure only); eq. (29)" causality="parameter" variability="tunable" initial="exact" declaredType="m/(s.N)" min="0" max="1" start="0"/>
    <Float64 name="blend_x2" valueReference="51" description="Delay-robust structure: share of the measured velocity in valve 1's flow compensation (the rest is the planned velocity)" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="1" start="0.3"/>
    <Float64 name="kz1_comp" valueReference="52" description="Delay-robust structure: position-error term in valve 1's flow-compensation velocity" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="16"/>
    <Float64 name="lead" valueReference="53" description="Delay-robust structure: lead of the compensated velocity, in samples (lead*T_s*x_r_ddot)" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="5" start="0.82"/>
    <Float64 name="gamma" valueReference="54" description="Adaptation rate Gamma_i of thetai; 0 freezes it; eq. (19) (units of the elements: s2/(kg2.m2), 1/m2, 1/s2, Pa.s/m3, Pa.m3/s, Pa.m3/s)" causality="parameter" variability="tunable" initial="exact" min="0" max="1000000000000" start="0 0 4500 0 0 0">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="gamma_p" valueReference="60" description="Adaptation rate of the pressure loop's theta_pi; eqs. (19), (35) (units of the elements: 1, m6/s2)" causality="parameter" variability="tunable" initial="exact" min="0" max="1000000000000" start="0 0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="theta_min" valueReference="62" description="Lower bound of [theta1 = 1/m, theta2 = b/m, theta3 = F_n/m (load over mass), theta4 = beta_e, theta5 = beta_e*Q1 deviation, theta6 = beta_e*Q2 deviation]; eq. (19) (units of the elements: 1/kg, 1/s, m/s2, Pa, Pa.m3/s, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="0.0016666666666666668 0 -250 500000000 -2000000 -2000000">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="theta_max" valueReference="68" description="Upper bound of [theta1 = 1/m, theta2 = b/m, theta3 = F_n/m (load over mass), theta4 = beta_e, theta5 = beta_e*Q1 deviation, theta6 = beta_e*Q2 deviation]; eq. (19) (units of the elements: 1/kg, 1/s, m/s2, Pa, Pa.m3/s, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="0.004 20 250 1500000000 2000000 2000000">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="theta_hat_0" valueReference="74" description="Initial estimate of [theta1 = 1/m, theta2 = b/m, theta3 = F_n/m (load over mass), theta4 = beta_e, theta5 = beta_e*Q1 deviation, theta6 = beta_e*Q2 deviation] (within its bounds); eq. (19) (units of the elements: 1/kg, 1/s, m/s2, Pa, Pa.m3/s, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="0.0025 5 0 800000000 0 0">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="theta_p_min" valueReference="80" description="Lower bound of the pressure loop's [theta_p1 = beta_e, theta_p2 = beta_e*Q_v2 deviation]; eqs. (32)-(35) (units of the elements: Pa, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="500000000 -2000000">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="theta_p_max" valueReference="82" description="Upper bound of the pressure loop's [theta_p1 = beta_e, theta_p2 = beta_e*Q_v2 deviation]; eqs. (32)-(35) (units of the elements: Pa, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="1500000000 2000000">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="theta_p_hat_0" valueReference="84" description="Initial estimate of the pressure loop's [theta_p1 = beta_e, theta_p2 = beta_e*Q_v2 deviation]; eqs. (32)-(35) (units of the elements: Pa, Pa.m3/s)" causality="parameter" variability="fixed" initial="exact" min="-1000000000000" max="1000000000000" start="800000000 0">
      <Dimension start="2"/>
    </Float64>
    <Int32 name="mode" valueReference="86" description="Controller: 1 = C1 constrained adaptive robust (planner + load estimation + flow-gain adaptation), 2 = C2 constrained deterministic robust (planner, no estimation or adaptation), 3 = C3 adaptive robust without the planner, 4 = practitioner's baseline (planner, P position feedback base_kx with planned-velocity feedforward through the orifice inversion, valve 2 holding base_p2 with a P loop base_kp2; for commissioning and as a fallback)" causality="parameter" variability="tunable" initial="exact" min="1" max="4" start="1"/>
    <Int32 name="structure" valueReference="87" description="Loop structure of modes 1-3: 1 = delay-robust backstepping (stable with one sample of loop delay), 2 = the paper as printed (needs same-instant measurements, i.e. a Gauss-Seidel master, and the gains listed in the documentation), 3 = observer-based flow control (default: load from the measured pressure force, adapted valve gains, no velocity feedback)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="3"/>
    <Int32 name="fault" valueReference="88" description="0 = normal; 1 = a non-finite input, 2 = a non-finite value inside the control law, 3 = a pressure below -P_margin or above 3*Ps (sensor fault or wrong unit), 4 = a position outside the stroke by more than x_margin, 5 = |x_dot| above x_dot_max, 6 = pressure levels that show another unit than Pa (kPa, bar, MPa), 7 = a position that looks like millimetres (or jumps faster than x_dot_max), 8 = overload: a pressure above Ps + P_margin (up to 3*Ps) from a load beyond the cylinder's capacity: in each fault case both valves are closed for that sample" causality="output" variability="discrete" initial="calculated" clocks="1000001"/>
    <Int32 name="samples" valueReference="89" description="Control updates committed since the start" causality="output" variability="discrete" initial="calculated" clocks="1000001"/>
    <Float64 name="m_min" valueReference="90" description="Smallest moving mass (piston, rod and load) the machine can have; theta_max_1 = 1/m_min when bounds_from_mass_and_load" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="10000000" start="250"/>
    <Float64 name="m_max" valueReference="91" description="Largest moving mass; theta_min_1 = 1/m_max when bounds_from_mass_and_load" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="10000000" start="600"/>
    <Float64 name="F_min" valueReference="92" description="Most negative external load in +x (a load resisting extension is negative); theta3 bounds = extremes of F/m over [F_min, F_max] x [m_min, m_max] when bounds_from_mass_and_load" causality="parameter" variability="fixed" initial="exact" declaredType="N" min="-1000000000" max="1000000000" start="-62500"/>
    <Float64 name="F_max" valueReference="93" description="Most positive external load in +x; see F_min" causality="parameter" variability="fixed" initial="exact" declaredType="N" min="-1000000000" max="1000000000" start="62500"/>
    <Boolean name="bounds_from_mass_and_load" valueReference="94" description="true: theta_min_1, theta_max_1, theta_min_3, theta_max_3 are derived from m_min, m_max, F_min, F_max (kg, N) and their own values are ignored; false: the theta bounds apply as given" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="stroke_margin_lo" valueReference="95" description="Usable stroke of the planner: [stroke_margin_lo, x_max - stroke_margin_hi]; x_r never leaves it and brakes in time for its ends, and an x_d outside it is clamped (one warning per excursion)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0" max="10" start="0.005"/>
    <Float64 name="stroke_margin_hi" valueReference="96" description="Distance of the usable stroke's upper end below x_max (see stroke_margin_lo)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0" max="10" start="0.005"/>
    <Float64 name="x_margin" valueReference="97" description="Plausibility: a measured position outside [-x_margin, x_max + x_margin] closes both valves (fault 4, or 7 when it looks like millimetres)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0" max="10" start="0.02"/>
    <Float64 name="x_dot_max" valueReference="98" description="Plausibility: a measured |x_dot| above it (fault 5), or a position moving faster than it between two samples (fault 7), closes both valves" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.001" max="1000" start="5"/>
    <Float64 name="obs_w" valueReference="99" description="Bandwidth of the load/velocity observer on the measured pressure force (poles at exp(-obs_w*T_s)); it gives F_hat (structure 3) and the velocity when velocity_source = 2" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="1" max="1000" start="100"/>
    <Float64 name="kx" valueReference="100" description="Structure 3: position gain of valve 1's velocity command x_r_dot + lead_ff*T_s*x_r_ddot - kx*(x - x_r)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="25"/>
    <Float64 name="lead_ff" valueReference="101" description="Structure 3: lead of the planned velocity, in samples, offsetting the sample-and-hold and loop delay" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="5" start="1"/>
    <Float64 name="kf" valueReference="102" description="Structure 3: force-error gain; valve 1 adds V1/(beta*A1)*kf*(F_Ld - F_L) with F_Ld = m*x_r_ddot + b*x_r_dot - F_hat" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="10"/>
    <Float64 name="kp_p2" valueReference="103" description="Structure 3: rod-pressure loop gain of valve 2 (outflow kp_p2*V2/beta*(P2 - P2_d) plus A2*x_r_dot)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="10"/>
    <Float64 name="p2_hold" valueReference="104" description="Structure 3: rod pressure held by valve 2, absolute, raised when chamber 1 would fall below P_eps" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="100000" max="100000000" start="3100000"/>
    <Float64 name="gamma_kv1" valueReference="105" description="Structure 3, C1/C3: adaptation rate of valve 1's flow-gain correction psi1 (d psi1/dt = -gamma_kv1*z1*v_ff); 0 freezes it at 1" causality="parameter" variability="tunable" initial="exact" declaredType="1/m2" min="0" max="1000000" start="1000"/>
    <Float64 name="gamma_kv2" valueReference="106" description="Structure 3, C1/C3: adaptation rate of valve 2's flow-gain correction psi2 (d psi2/dt = gamma_kv2*e_p2*v_ff); 0 freezes it at 1" causality="parameter" variability="tunable" initial="exact" declaredType="1/(Pa.m)" min="0" max="0.001" start="0.000001"/>
    <Float64 name="psi_min" valueReference="107" description="Lower bound of the flow-gain corrections psi = kv_assumed/kv_true" causality="parameter" variability="fixed" initial="exact" declaredType="1" min="0.01" max="1" start="0.5"/>
    <Float64 name="psi_max" valueReference="108" description="Upper bound of the flow-gain corrections psi = kv_assumed/kv_true" causality="parameter" variability="fixed" initial="exact" declaredType="1" min="1" max="100" start="2"/>
    <Float64 name="base_kx" valueReference="109" description="Mode 4 baseline: position gain of valve 1's velocity command x_r_dot - base_kx*(x - x_r)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="16"/>
    <Float64 name="base_kp2" valueReference="110" description="Mode 4 baseline: rod-pressure loop gain of valve 2" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="50"/>
    <Float64 name="base_p2" valueReference="111" description="Mode 4 baseline: fixed rod-pressure reference, absolute" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="100000" max="100000000" start="3100000"/>
    <Int32 name="velocity_source" valueReference="112" description="Piston velocity: 1 = the x_dot input, 2 = estimated inside the controller from x and the measured pressure force (the x_dot input is then ignored)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Int32 name="meas_delay" valueReference="113" description="Known delay of the measurements in samples (sensor and bus, not the master's exchange): structure 3 and mode 4 compare the measured x with the plan of that many samples earlier" causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="0"/>
    <Float64 name="kx_hold" valueReference="114" description="Structure 3: position gain at rest; the gain blends from kx_hold (planned speed 0) to kx (planned speed &gt;= v_sched), because closed valves give the hydraulic mode no damping" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="10"/>
    <Float64 name="v_sched" valueReference="115" description="Structure 3: planned speed from which the full position gain kx applies" causality="parameter" variability="tunable" initial="exact" declaredType="m/s" min="0.0001" max="10" start="0.05"/>
    <Float64 name="c_load" valueReference="116" description="Structure 3: share of the load-change compressibility volume fed forward, c_load*V1/(beta*A1)*dF_hat/dt" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="2" start="0"/>
    <Float64 name="kf_lead" valueReference="117" description="Structure 3: lead of the force-error term in samples, kf*(z3 + kf_lead*(F_L(k) - F_L(k-1)))" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="5" start="0.25"/>
    <Float64 name="p2_band" valueReference="118" description="Structure 3: rod-pressure error (a difference) at which the pressure gain has doubled; the gain is kp_p2*(1 + |P2 - P2_d|/p2_band), soft for noise, stiff near cavitation or supply" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="1000" max="100000000" start="300000"/>
    <Float64 name="kf_hold" valueReference="119" description="Structure 3: force-error gain at rest; blends to kf with the planned speed like kx_hold" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="1000" start="2"/>
    <Float64 name="z1_lp" valueReference="120" description="Structure 3: corner of a first-order low-pass on the fed-back position error (0 = none); lowers the position loop's gain at the hydraulic mode of a soft (low beta_e, heavy) plant" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0" max="10000" start="100"/>
    <Float64 name="dp_meter_out" valueReference="121" description="Structure 3: pressure margin (a difference) of the meter-out chamber above what its fully open valve needs to pass the planned flow to tank; P2_d rises until chamber 1 (retracting) or chamber 2 (extending) holds Pt + (Q_out/kv)^2 + dp_meter_out, so either direction works whatever the load's sign" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="0" max="100000000" start="500000"/>
    <Float64 name="p2_fall" valueReference="122" description="Structure 3: fastest fall of the rod-pressure reference P2_d (0 = no limit): a sudden drop would let the rod chamber bleed faster than valve 1 can refill chamber 1" causality="parameter" variability="tunable" initial="exact" declaredType="Pa/s" min="0" max="1000000000000" start="20000000"/>
    <Float64 name="overlap" valueReference="123" description="Known spool overlap of both valves (datasheet), a dead band as a share of the stroke: every command is passed through its inverse, so the overlapped valves open as far as the law asks (0 = zero-lapped)" causality="parameter" variability="fixed" initial="exact" declaredType="1" min="0" max="0.5" start="0"/>
    <Float64 name="ki_hold" valueReference="124" description="Structure 3: integral gain at rest: while the plan is at rest and the piston stuck (|x_dot| &lt; v_stuck), valve 1 adds the velocity command v_i, dv_i/dt = -ki_hold*z1 (|z1| &gt; z_i), against what a leak or a residual dead band leaves (0 = none)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s2" min="0" max="10000" start="50"/>
    <Float64 name="z_i" valueReference="125" description="Structure 3: position error below which the integral at rest holds its value" causality="parameter" variability="tunable" initial="exact" declaredType="m" min="0" max="1" start="0.00002"/>
    <Float64 name="v_i_max" valueReference="126" description="Structure 3: bound of the integral velocity command at rest (a trim: it does not push through a dead band the controller is not told of)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0" max="1" start="0.002"/>
    <Float64 name="v_stuck" valueReference="127" description="Structure 3: speed below which the piston counts as stuck for the integral at rest" causality="parameter" variability="tunable" initial="exact" declaredType="m/s" min="0" max="1" start="0.0003"/>
    <Float64 name="gamma_ov" valueReference="128" description="Structure 3: rate of the overlap estimates (share of the stroke per second): a valve that passes less than r_ov of the flow a steady command asks of it (the flow observed from both chamber pressures and the position) moves its estimate at once to the dead band that passes the observed share, and raises it at this rate while less than r_ov/2 passes; one that passes more than 1/r_ov of it lowers it likewise (0 = the told overlap stays)" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0" max="100" start="0.2"/>
    <Float64 name="ov_max" valueReference="129" description="Structure 3: upper bound of the overlap estimates (&gt;= overlap)" causality="parameter" variability="fixed" initial="exact" declaredType="1" min="0" max="0.5" start="0.1"/>
    <Float64 name="w_ov" valueReference="130" description="Structure 3: corner of the low-passes of the overlap estimate's flow observer (below the spool's bandwidth)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0.001" max="10000" start="30"/>
    <Float64 name="r_ov" valueReference="131" description="Structure 3: share of the asked flow below which a valve counts as swallowing a steady command (above its inverse, as opening beyond it); below what a bulk modulus, volume or gain other than assumed shows" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0.001" max="0.999" start="0.15"/>
    <Float64 name="u_ov" valueReference="132" description="Structure 3: smallest low-passed opening asked of a valve that the overlap estimate judges" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0.000001" max="1" start="0.001"/>
    <Float64 name="s_ov" valueReference="133" description="Structure 3: steadiness of a judged command: |u - u_f| &lt;= s_ov*|u_f| against its low-pass, same sign" causality="parameter" variability="tunable" initial="exact" declaredType="1" min="0" max="0.999" start="0.2"/>
    <Float64 name="t_ov" valueReference="134" description="Structure 3: how long a command must have been steady before the overlap estimate judges it (longer than a lagging spool's and the observer's transients)" causality="parameter" variability="tunable" initial="exact" declaredType="s" min="0" max="100" start="0.1"/>
    <Float64 name="base_p1" valueReference="135" description="Mode 4: head-side pressure, absolute, that the rod-pressure reference keeps at least, from the load the pressure sensors show: P2_d = max(base_p2, (base_p1*A1 + P2*A2 - P1*A1)/A2) (0 = base_p2 alone)" causality="parameter" variability="tunable" initial="exact" declaredType="Pa [bar]" min="0" max="100000000" start="3500000"/>
    <Float64 name="base_w_load" valueReference="136" description="Mode 4: corner of the low-pass on the measured load" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0.001" max="10000" start="20"/>
    <Boolean name="enable" valueReference="137" description="The machine's enable: while false both valves are closed, the plan follows the measured position at rest and the estimates and adaptations are frozen; when it turns true the plan starts from the measured position at rest, so the commands change no faster than the planner's limits allow" causality="input" variability="discrete" clocks="1000001" start="true"/>
    <Int32 name="reference_mode" valueReference="138" description="What the x_d input is: 1 = a position reference (m); 2 = a velocity command (m/s, e.g. a joystick) that the planner integrates within v_min..v_max, a_min..a_max and the usable stroke, braking in time for the stroke's ends" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="ref_w" valueReference="139" description="Bandwidth of the reference's tracking filter (poles at exp(-ref_w*dt)), used where x_d's own differences cannot be trusted (held, quantized, noisy references or missed updates)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="1" max="1000" start="45"/>
    <Float64 name="ref_jerk" valueReference="140" description="Largest jerk of the differenced x_d that is still trusted; beyond it the tracking filter's estimate replaces the differences" causality="parameter" variability="fixed" initial="exact" declaredType="m/s3" min="0" max="1000000" start="50"/>
    <Int32 name="input_time" valueReference="141" description="When the inputs set before a communication step were taken, for steps other than T_s: 1 = at the step's start (FMI's meaning: a Jacobi master, or Gauss-Seidel stepping the controller first); 2 = at its end (Gauss-Seidel stepping the plant first, then passing its new outputs). Their age inside the step is compensated as a known delay" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="w_p2" valueReference="142" description="Structure 3: corner of a low-pass on the rod-pressure error P2 - P2_d, used only with a delayed measurement (meas_delay &gt;= 1), so that the slow rod-pressure loop leaves the lightly damped hydraulic mode alone (0 = none)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0" max="10000" start="100"/>
    <Float64 name="w_stuck" valueReference="143" description="Structure 3: corner of the low-pass on the velocity that the stuck test of the integral at rest reads (v_stuck), so that velocity noise does not keep the integral from acting against friction (0 = none)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0" max="10000" start="10"/>
    <Float64 name="w_db" valueReference="144" description="Structure 3: corner of the low-pass that steadies each valve's command while it lies inside its dead band (overlap, told or estimated), where the spool passes no flow, so that measurement noise at rest does not move the spool through the dead band's inverse (0 = none)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" min="0" max="10000" start="10"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="6" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="7" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="8" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="9" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="10" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="11" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="12" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="13" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="14" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="15" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="16" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="17" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="23" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="88" dependencies="0 1 2 3 4 137 1000001"/>
    <Output valueReference="89" dependencies="0 1 2 3 4 137 1000001"/>
  </ModelStructure>
</fmiModelDescription>
