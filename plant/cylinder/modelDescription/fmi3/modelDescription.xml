<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="hydraulic_servo_cylinder" instantiationToken="{1c98d40e-32d8-7a15-a140-787008d72118}" description="The single-rod cylinder and link of hydraulic_servo alone (eq. 25-28 without the valve): flows Q1, Q2 into the chambers and the load F_ext in, chamber pressures, piston and link angle out" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi3 layer" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="hydraulic_servo_cylinder" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="6e4"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Sample instants, mode changes and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="40" stepSize="2e-3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="2147483647" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="F_ext" valueReference="1" description="external load on the piston, positive against extension (adds to F_d of eq. 27)" causality="input" variability="continuous" unit="N" min="-1e6" max="1e6" start="0"/>
    <Float64 name="Q1" valueReference="2" description="flow into chamber 1 (from the valve), up to ±600 l/min" causality="input" variability="continuous" unit="m3/s" displayUnit="l/min" min="-0.01" max="0.01" start="0"/>
    <Float64 name="Q2" valueReference="3" description="flow into chamber 2 (from the valve), up to ±600 l/min" causality="input" variability="continuous" unit="m3/s" displayUnit="l/min" min="-0.01" max="0.01" start="0"/>
    <Float64 name="theta" valueReference="10" description="link angle θ1 (eq. 25: x_p = x_p0 + R·θ1)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="omega" valueReference="11" description="link angular velocity θ̇1" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="theta_meas" valueReference="12" description="encoder reading: theta quantized to encoder_resolution" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="x_p" valueReference="13" description="piston position x_L (0 .. stroke)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v_p" valueReference="14" description="piston velocity ẋ_L" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="p1" valueReference="15" description="cap-side chamber pressure P1 (eq. 28)" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa"/>
    <Float64 name="p2" valueReference="16" description="rod-side chamber pressure P2 (eq. 28)" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa"/>
    <Float64 name="F_hyd" valueReference="18" description="hydraulic force A1·P1 − A2·P2 on the piston" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="F_stop" valueReference="19" description="end-stop force on the piston" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Int32 name="n_steps" valueReference="20" description="accepted internal integrator steps since initialization" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="n_rejected" valueReference="21" description="rejected internal integrator steps since initialization" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="theta_start" valueReference="101" description="initial link angle" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="encoder_resolution" valueReference="102" description="encoder quantum (0.018°, Section 5); 0 turns quantization off" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="3.1415926535897925e-4"/>
    <Float64 name="d_bore" valueReference="103" description="piston (bore) diameter; A1 = π/4·d_bore²" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-3" max="1" start="0.04"/>
    <Float64 name="d_rod" valueReference="104" description="rod diameter; A2 = π/4·(d_bore² − d_rod²)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="0.99" start="0.02"/>
    <Float64 name="stroke" valueReference="105" description="stroke L: end stops at x_p = 0 and x_p = L" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-3" max="10" start="0.2"/>
    <Float64 name="V01" valueReference="106" description="dead volume of chamber 1 (at x_p = 0)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="1e-9" max="1" start="4e-5"/>
    <Float64 name="V02" valueReference="107" description="dead volume of chamber 2 (at x_p = L)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="1e-9" max="1" start="4e-5"/>
    <Float64 name="R" valueReference="108" description="link radius of eq. 25 (x_p = x_p0 + R·θ)" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-3" max="10" start="0.2"/>
    <Float64 name="x_p0" valueReference="109" description="piston position at θ = 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.02"/>
    <Float64 name="beta_e" valueReference="112" description="effective bulk modulus βe" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="1e6" max="1e11" start="1e9"/>
    <Float64 name="Ct" valueReference="113" description="internal (cross-piston) leakage coefficient" causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0" max="1e-9" start="2e-13"/>
    <Float64 name="b" valueReference="130" description="viscous friction on the piston" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="1e7" start="2e3"/>
    <Float64 name="m_piston" valueReference="131" description="mass of piston and rod" causality="parameter" variability="fixed" initial="exact" unit="kg" min="1e-3" max="1e4" start="3"/>
    <Float64 name="J_link" valueReference="132" description="inertia of the link (with its load) about the joint" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="1e4" start="6"/>
    <Float64 name="m_load" valueReference="133" description="mass of link and load, for gravity" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="1e4" start="20"/>
    <Float64 name="r_load" valueReference="134" description="distance joint to centre of gravity (horizontal at θ = 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.45"/>
    <Float64 name="g" valueReference="135" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="-100" max="100" start="9.81"/>
    <Float64 name="k_stop" valueReference="140" description="end-stop stiffness" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="1" max="1e10" start="1e8"/>
    <Float64 name="d_stop" valueReference="141" description="end-stop damping (full at delta_stop)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="1e8" start="2e5"/>
    <Float64 name="delta_stop" valueReference="142" description="penetration over which the end-stop damping ramps up from 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-9" max="1" start="1e-4"/>
    <Float64 name="p_vap" valueReference="150" description="vapour bound (gauge, like Ps and Pt): pressures stay above it" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="-1e6" max="-1e3" start="-95000"/>
    <Float64 name="p_cav" valueReference="151" description="band above p_vap in which the bulk modulus falls to 0" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="1" max="5e5" start="5e4"/>
    <Float64 name="rtol" valueReference="170" description="relative tolerance of the embedded Runge-Kutta pair (absolute ones scale with it)" causality="parameter" variability="fixed" initial="exact" min="1e-13" max="0.01" start="1e-6"/>
    <Float64 name="h_max" valueReference="171" description="largest internal step" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1e3" start="0.01"/>
    <Float64 name="A1" valueReference="200" description="cap-side piston area" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m2"/>
    <Float64 name="A2" valueReference="201" description="rod-side (annulus) piston area" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m2"/>
    <Float64 name="m_eq" valueReference="203" description="equivalent mass at the piston m_piston + J_link/R²" causality="calculatedParameter" variability="fixed" initial="calculated" unit="kg"/>
    <Float64 name="omega_h" valueReference="204" description="hydraulic natural frequency √(βe(A1²/V1 + A2²/V2)/m_eq) at theta_start" causality="calculatedParameter" variability="fixed" initial="calculated" unit="1/s"/>
    <Float64 name="p_start" valueReference="205" description="initial pressure of both chambers (static equilibrium at u = 0)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="Pa" displayUnit="MPa"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="11" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="12" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="13" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="14" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="15" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="16" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="18" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="19" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="20" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="21" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="200" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="201" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="203" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="204" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
    <InitialUnknown valueReference="205" dependencies="101 102 103 104 105 106 107 108 109 112 113 130 131 132 133 134 135 140 141 142 150 151 170 171"/>
  </ModelStructure>
</fmiModelDescription>
