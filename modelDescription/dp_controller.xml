<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="dp_controller" guid="{1a0ca36f-0c61-1bfe-0f71-8db9b4c3a3d7}" description="Digital position and heading controller of the drilling vessel Pelican: wave filters, zoned PID, wind feed-forward, thrust allocation with heading priority" author="dp-sim developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dp_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="kt" factor="1.9438444924406046"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
      <DisplayUnit name="t" factor="0.00010197162129779283"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
      <DisplayUnit name="t.m" factor="0.00010197162129779283"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
      <DisplayUnit name="kN.m/deg" factor="1.7453292519943296e-5"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (illegal calls, bad values)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (panics inside the model)"/>
    <Category name="logEvents" description="Model events: sensor updates, degraded timing, saturation, data loaded"/>
    <Category name="logCalls" description="Every FMI call with its arguments (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="3600.0" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="ctrl.data" valueReference="0" description="Controller data set (TOML): filters, wind coefficients, thrust-pitch data; a path inside the FMU's resources or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="controller.toml"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.period" valueReference="1" description="Sampling and computation period T" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="s" min="0.01" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.k_a" valueReference="2" description="x channel gain K, zone A (and B)" causality="parameter" variability="tunable" initial="exact">
      <Real start="15282.0" unit="N/m" displayUnit="kN/m" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.ti_a" valueReference="3" description="x channel integral time tau_i, zones A and B (zone C keeps K/tau_i)" causality="parameter" variability="tunable" initial="exact">
      <Real start="333.333" unit="s" min="0.1" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.td_a" valueReference="4" description="x channel derivative time tau_d, zone A" causality="parameter" variability="tunable" initial="exact">
      <Real start="53.3333" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.td_b" valueReference="5" description="x channel derivative time tau_d, zone B" causality="parameter" variability="tunable" initial="exact">
      <Real start="66.6667" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.k_c" valueReference="6" description="x channel gain K, zone C" causality="parameter" variability="tunable" initial="exact">
      <Real start="22923.0" unit="N/m" displayUnit="kN/m" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.x.td_c" valueReference="7" description="x channel derivative time tau_d, zone C" causality="parameter" variability="tunable" initial="exact">
      <Real start="66.6667" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.k_a" valueReference="8" description="y channel gain K, zone A (and B)" causality="parameter" variability="tunable" initial="exact">
      <Real start="26910.0" unit="N/m" displayUnit="kN/m" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.ti_a" valueReference="9" description="y channel integral time tau_i, zones A and B (zone C keeps K/tau_i)" causality="parameter" variability="tunable" initial="exact">
      <Real start="333.333" unit="s" min="0.1" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.td_a" valueReference="10" description="y channel derivative time tau_d, zone A" causality="parameter" variability="tunable" initial="exact">
      <Real start="53.3333" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.td_b" valueReference="11" description="y channel derivative time tau_d, zone B" causality="parameter" variability="tunable" initial="exact">
      <Real start="66.6667" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.k_c" valueReference="12" description="y channel gain K, zone C" causality="parameter" variability="tunable" initial="exact">
      <Real start="40365.0" unit="N/m" displayUnit="kN/m" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.y.td_c" valueReference="13" description="y channel derivative time tau_d, zone C" causality="parameter" variability="tunable" initial="exact">
      <Real start="66.6667" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.psi.k" valueReference="14" description="Heading channel gain K" causality="parameter" variability="tunable" initial="exact">
      <Real start="40669700.0" unit="N.m/rad" displayUnit="kN.m/deg" min="0.0" max="10000000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.psi.ti" valueReference="15" description="Heading channel integral time tau_i" causality="parameter" variability="tunable" initial="exact">
      <Real start="285.714" unit="s" min="0.1" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pid.psi.td" valueReference="16" description="Heading channel derivative time tau_d" causality="parameter" variability="tunable" initial="exact">
      <Real start="45.7143" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zone.x_a" valueReference="17" description="Zone boundary x_A (zone A: |x| &lt;= x_A)" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.0" unit="m" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zone.x_b" valueReference="18" description="Zone boundary x_B (zone C: |x| &gt; x_B)" causality="parameter" variability="tunable" initial="exact">
      <Real start="5.0" unit="m" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zone.y_a" valueReference="19" description="Zone boundary y_A (zone A: |y| &lt;= y_A)" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.0" unit="m" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zone.y_b" valueReference="20" description="Zone boundary y_B (zone C: |y| &gt; y_B)" causality="parameter" variability="tunable" initial="exact">
      <Real start="5.0" unit="m" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zone.transfer_time" valueReference="21" description="Time over which the demand moves to the new zone's gains (no bump at the switch)" causality="parameter" variability="tunable" initial="exact">
      <Real start="20.0" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="filter.bypass" valueReference="22" description="Bypass the position and heading wave filters (for studies)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ff.on" valueReference="23" description="Wind feed-forward on" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="ff.gain" valueReference="24" description="Wind feed-forward gain H_w (about -1)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.0" unit="1" min="-5.0" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ff.filter" valueReference="25" description="Low-pass filter on the measured wind" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="hp.on" valueReference="26" description="Heading control priority when the bow or stern group saturates" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_prop" valueReference="27" description="Share of the propellers' nominal thrust lost in service that the allocation allows for (limits and pitch use (1 - loss) x nominal)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_bow" valueReference="28" description="Share of the bow thrusters' nominal thrust lost in service that the allocation allows for" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_stern" valueReference="29" description="Share of the stern thrusters' nominal thrust lost in service that the allocation allows for" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.north" valueReference="30" description="Seabed transponder north of the well-head" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.east" valueReference="31" description="Seabed transponder east of the well-head" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_x" valueReference="32" description="Warm start: initial integral term of the x channel (the surge force it holds at equilibrium, ship axes)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N" displayUnit="kN" min="-100000000.0" max="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_y" valueReference="33" description="Warm start: initial integral term of the y channel (the sway force it holds at equilibrium, ship axes)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N" displayUnit="kN" min="-100000000.0" max="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_psi" valueReference="34" description="Warm start: initial integral term of the heading channel (the yaw moment it holds at equilibrium)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N.m" displayUnit="kN.m" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_1" valueReference="35" description="Unit prop_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_2" valueReference="36" description="Unit prop_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_1" valueReference="37" description="Unit bow_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_2" valueReference="38" description="Unit bow_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_3" valueReference="39" description="Unit bow_3 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_1" valueReference="40" description="Unit stern_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_2" valueReference="41" description="Unit stern_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_x" valueReference="42" description="Acoustic position relative to the transponder, ship x axis" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_y" valueReference="43" description="Acoustic position relative to the transponder, ship y axis" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.heading" valueReference="44" description="Gyro-compass heading" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_speed" valueReference="45" description="Measured relative wind speed" causality="input" variability="continuous">
      <Real start="0.0" unit="m/s" displayUnit="kt" min="0.0" max="200.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_dir" valueReference="46" description="Measured relative wind direction (where it travels, off the bow, clockwise)" causality="input" variability="continuous">
      <Real start="3.141592653589793" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="ref.north" valueReference="47" description="Reference position north of the well-head" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="ref.east" valueReference="48" description="Reference position east of the well-head" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="ref.heading" valueReference="49" description="Reference heading" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_1" valueReference="50" description="Pitch-diameter ratio command of prop_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_2" valueReference="51" description="Pitch-diameter ratio command of prop_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_1" valueReference="52" description="Pitch-diameter ratio command of bow_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_2" valueReference="53" description="Pitch-diameter ratio command of bow_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_3" valueReference="54" description="Pitch-diameter ratio command of bow_3" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_1" valueReference="55" description="Pitch-diameter ratio command of stern_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_2" valueReference="56" description="Pitch-diameter ratio command of stern_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.prop_1" valueReference="57" description="Thrust requested from prop_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.prop_2" valueReference="58" description="Thrust requested from prop_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_1" valueReference="59" description="Thrust requested from bow_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_2" valueReference="60" description="Thrust requested from bow_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_3" valueReference="61" description="Thrust requested from bow_3 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.stern_1" valueReference="62" description="Thrust requested from stern_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.stern_2" valueReference="63" description="Thrust requested from stern_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.fx" valueReference="64" description="Total surge force demand (PID plus feed-forward)" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.fy" valueReference="65" description="Total sway force demand (PID plus feed-forward)" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.mz" valueReference="66" description="Total yaw moment demand (PID plus feed-forward)" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="ff.fx" valueReference="67" description="Feed-forward part of the surge demand" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="ff.fy" valueReference="68" description="Feed-forward part of the sway demand" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="ff.mz" valueReference="69" description="Feed-forward part of the yaw demand" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.fx" valueReference="70" description="Surge force the allocation could give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.fy" valueReference="71" description="Sway force the allocation could give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.mz" valueReference="72" description="Yaw moment the allocation could give" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="err.x" valueReference="73" description="Position error x (reference minus actual), ship axes" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.y" valueReference="74" description="Position error y (reference minus actual), ship axes" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.heading" valueReference="75" description="Heading error (reference minus actual), -180..180 deg" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="err.x_filt" valueReference="76" description="Filtered position error x" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.y_filt" valueReference="77" description="Filtered position error y" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.heading_filt" valueReference="78" description="Filtered heading error" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="zone.x" valueReference="79" description="Active control zone in x: 1 = A, 2 = B, 3 = C" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="zone.y" valueReference="80" description="Active control zone in y: 1 = A, 2 = B, 3 = C" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="gain.x.k" valueReference="81" description="x gain K in use" causality="output" variability="discrete">
      <Real unit="N/m" displayUnit="kN/m"/>
    </ScalarVariable>
    <ScalarVariable name="gain.x.ti" valueReference="82" description="x integral time in use" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="gain.x.td" valueReference="83" description="x derivative time in use" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="gain.y.k" valueReference="84" description="y gain K in use" causality="output" variability="discrete">
      <Real unit="N/m" displayUnit="kN/m"/>
    </ScalarVariable>
    <ScalarVariable name="gain.y.ti" valueReference="85" description="y integral time in use" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="gain.y.td" valueReference="86" description="y derivative time in use" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="hp.active" valueReference="87" description="Heading priority is shaping the lateral allocation" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.prop" valueReference="88" description="Propeller group saturated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.bow" valueReference="89" description="Bow thruster group saturated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.stern" valueReference="90" description="Stern thruster group saturated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.samples" valueReference="91" description="Samples computed so far" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
