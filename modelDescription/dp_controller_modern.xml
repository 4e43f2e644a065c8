<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="dp_controller_modern" guid="{4652456e-5531-0ff0-f727-53aff70e4d29}" description="Model-based DP controller for the drilling vessel Pelican: passive nonlinear observer, PD with bias and wind feed-forward, QP thrust allocation with rate limits and heading priority, dead reckoning; interchangeable with dp_controller" author="dp-sim developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dp_controller_modern" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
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
    <ScalarVariable name="ctrl.data" valueReference="0" description="Controller data set (TOML): low-frequency model, wind coefficients, thrust-pitch data, units; a path inside the FMU's resources or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="controller_modern.toml"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.period" valueReference="1" description="Sampling and computation period T" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="s" min="0.01" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.w0" valueReference="2" description="Observer wave model peak frequency w0 (the design sea's spectral peak)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.4" unit="rad/s" min="0.05" max="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.lambda" valueReference="3" description="Observer wave model relative damping lambda" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="1" min="0.01" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.zeta_n" valueReference="4" description="Observer notch damping zeta_n" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.1" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.wc_ratio" valueReference="5" description="Observer cut-off wc as a multiple of w0" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.0" unit="1" min="1.01" max="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.k4" valueReference="6" description="Observer velocity injection per unit mass k4 (K4 = mass x k4)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.02" unit="1" min="0.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.k3" valueReference="7" description="Observer bias injection per unit mass k3 (K3 = mass x k3)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0004" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.t_bias" valueReference="8" description="Observer bias time constant" causality="parameter" variability="tunable" initial="exact">
      <Real start="10000.0" unit="s" min="1.0" max="10000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="obs.substeps" valueReference="9" description="Runge-Kutta steps of the observer per sample" causality="parameter" variability="tunable" initial="exact">
      <Integer start="5" min="1" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="obs.feed_demand" valueReference="10" description="Feed the observer the demand instead of the achieved thrust (a study switch: the bias then winds up when units saturate)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.wn_x" valueReference="11" description="Surge closed-loop natural frequency (Kp = mass wn^2, Kd = 2 zeta wn mass)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad/s" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.wn_y" valueReference="12" description="Sway closed-loop natural frequency" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.05" unit="rad/s" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.wn_psi" valueReference="13" description="Yaw closed-loop natural frequency" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad/s" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.zeta_x" valueReference="14" description="Surge relative damping" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.zeta_y" valueReference="15" description="Sway relative damping" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.zeta_psi" valueReference="16" description="Yaw relative damping" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.bias_ff" valueReference="17" description="Bias feed-forward factor beta (1: the full bias estimate)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.ki_frac" valueReference="18" description="Integral gain as a fraction of wn x Kp (0: none; the bias estimate removes the steady error)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.ref_filter" valueReference="19" description="Third-order reference filter on set-point moves" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.ref_wn" valueReference="20" description="Reference filter natural frequency" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.05" unit="rad/s" min="0.001" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="posref.freeze_time" valueReference="21" description="A fix unchanged for longer than this (longer than the fix period) while the ship is estimated to move counts as frozen (0: no test)" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.0" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="posref.freeze_speed" valueReference="22" description="Estimated speed above which an unchanged fix counts as frozen" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.02" unit="m/s" min="0.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="posref.max_innovation" valueReference="23" description="A fix farther than this from the estimate is rejected (0: no test)" causality="parameter" variability="tunable" initial="exact">
      <Real start="5.0" unit="m" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="posref.reject_limit" valueReference="24" description="Rejections in a row that make the reference invalid (dead reckoning)" causality="parameter" variability="tunable" initial="exact">
      <Integer start="3" min="1" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="dr.ramp_time" valueReference="25" description="On re-acquisition the position injection returns linearly over this time" causality="parameter" variability="tunable" initial="exact">
      <Real start="20.0" unit="s" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="ff.on" valueReference="26" description="Wind feed-forward on" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="ff.gain" valueReference="27" description="Wind feed-forward gain (about -1)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.0" unit="1" min="-5.0" max="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ff.filter" valueReference="28" description="Low-pass filter on the measured wind" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="hp.on" valueReference="29" description="Heading priority: the yaw residual costs alloc.q_n, not alloc.q_x" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_prop" valueReference="30" description="Share of the propellers' nominal thrust lost in service that the allocation allows for (limits and pitch use (1 - loss) x nominal)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_bow" valueReference="31" description="Share of the bow thrusters' nominal thrust lost in service that the allocation allows for" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.loss_stern" valueReference="32" description="Share of the stern thrusters' nominal thrust lost in service that the allocation allows for" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.q_x" valueReference="33" description="Weight of the scaled surge residual" causality="parameter" variability="tunable" initial="exact">
      <Real start="1000.0" unit="1" min="1e-6" max="1000000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.q_y" valueReference="34" description="Weight of the scaled sway residual" causality="parameter" variability="tunable" initial="exact">
      <Real start="1000.0" unit="1" min="1e-6" max="1000000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.q_n" valueReference="35" description="Weight of the scaled yaw residual (heading priority: q_n &gt;&gt; q_x, q_y)" causality="parameter" variability="tunable" initial="exact">
      <Real start="10000000.0" unit="1" min="1e-6" max="1000000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.rho" valueReference="36" description="Weight of the change from the previous sample's thrust (smoothing)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="1" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.rate_main" valueReference="37" description="Main propellers' thrust rate limit, effective thrust per second" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.090909" unit="1" min="0.001" max="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.rate_tunnel" valueReference="38" description="Tunnel thrusters' thrust rate limit, effective thrust per second" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.133333" unit="1" min="0.001" max="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.north" valueReference="39" description="Seabed transponder north of the well-head" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.east" valueReference="40" description="Seabed transponder east of the well-head" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_x" valueReference="41" description="Warm start: the surge force held at equilibrium (ship axes, less the wind feed-forward), the initial bias estimate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N" displayUnit="kN" min="-100000000.0" max="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_y" valueReference="42" description="Warm start: the sway force held at equilibrium (ship axes, less the wind feed-forward), the initial bias estimate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N" displayUnit="kN" min="-100000000.0" max="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.integral_psi" valueReference="43" description="Warm start: the yaw moment held at equilibrium (less the wind feed-forward), the initial bias estimate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="N.m" displayUnit="kN.m" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_1" valueReference="44" description="Unit prop_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_2" valueReference="45" description="Unit prop_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_1" valueReference="46" description="Unit bow_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_2" valueReference="47" description="Unit bow_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_3" valueReference="48" description="Unit bow_3 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_1" valueReference="49" description="Unit stern_1 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_2" valueReference="50" description="Unit stern_2 available to the allocation" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_x" valueReference="51" description="Acoustic position relative to the transponder, ship x axis" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_y" valueReference="52" description="Acoustic position relative to the transponder, ship y axis" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_valid" valueReference="53" description="The acoustic reference's own validity flag (false: dead reckoning)" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.heading" valueReference="54" description="Gyro-compass heading" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_speed" valueReference="55" description="Measured relative wind speed" causality="input" variability="continuous">
      <Real start="0.0" unit="m/s" displayUnit="kt" min="0.0" max="200.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_dir" valueReference="56" description="Measured relative wind direction (where it travels, off the bow, clockwise)" causality="input" variability="continuous">
      <Real start="3.141592653589793" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="ref.north" valueReference="57" description="Reference position north of the well-head" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="ref.east" valueReference="58" description="Reference position east of the well-head" causality="input" variability="continuous">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="ref.heading" valueReference="59" description="Reference heading" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_1" valueReference="60" description="Pitch-diameter ratio command of prop_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_2" valueReference="61" description="Pitch-diameter ratio command of prop_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_1" valueReference="62" description="Pitch-diameter ratio command of bow_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_2" valueReference="63" description="Pitch-diameter ratio command of bow_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_3" valueReference="64" description="Pitch-diameter ratio command of bow_3" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_1" valueReference="65" description="Pitch-diameter ratio command of stern_1" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_2" valueReference="66" description="Pitch-diameter ratio command of stern_2" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.prop_1" valueReference="67" description="Thrust requested from prop_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.prop_2" valueReference="68" description="Thrust requested from prop_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_1" valueReference="69" description="Thrust requested from bow_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_2" valueReference="70" description="Thrust requested from bow_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.bow_3" valueReference="71" description="Thrust requested from bow_3 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.stern_1" valueReference="72" description="Thrust requested from stern_1 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_req.stern_2" valueReference="73" description="Thrust requested from stern_2 by the allocation" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.fx" valueReference="74" description="Total surge force demand (PD, bias and wind feed-forward)" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.fy" valueReference="75" description="Total sway force demand (PD, bias and wind feed-forward)" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="demand.mz" valueReference="76" description="Total yaw moment demand (PD, bias and wind feed-forward)" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="ff.fx" valueReference="77" description="Wind feed-forward part of the surge demand" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="ff.fy" valueReference="78" description="Wind feed-forward part of the sway demand" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="ff.mz" valueReference="79" description="Wind feed-forward part of the yaw demand" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.fx" valueReference="80" description="Surge force the allocation could give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.fy" valueReference="81" description="Sway force the allocation could give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="achieved.mz" valueReference="82" description="Yaw moment the allocation could give" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="err.x" valueReference="83" description="Position error x (reference minus actual), ship axes" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.y" valueReference="84" description="Position error y (reference minus actual), ship axes" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err.heading" valueReference="85" description="Heading error (reference minus actual), -180..180 deg" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="est.north" valueReference="86" description="Low-frequency north position estimate" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="est.east" valueReference="87" description="Low-frequency east position estimate" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="est.heading" valueReference="88" description="Low-frequency heading estimate" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="est.u" valueReference="89" description="Surge velocity estimate" causality="output" variability="discrete">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="est.v" valueReference="90" description="Sway velocity estimate" causality="output" variability="discrete">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="est.r" valueReference="91" description="Yaw rate estimate" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="est.wf_north" valueReference="92" description="Wave-frequency motion estimate, north" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="est.wf_east" valueReference="93" description="Wave-frequency motion estimate, east" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="est.wf_heading" valueReference="94" description="Wave-frequency yaw estimate" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="bias.north" valueReference="95" description="Bias force estimate, north" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="bias.east" valueReference="96" description="Bias force estimate, east" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="bias.mz" valueReference="97" description="Bias yaw moment estimate" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="dr.active" valueReference="98" description="Dead reckoning: the position reference is lost or rejected" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="dr.elapsed" valueReference="99" description="Time in dead reckoning (0 when not)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="posref.rejected" valueReference="100" description="Fixes rejected by the innovation test so far" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="alloc.slack_x" valueReference="101" description="Surge demand the allocation could not give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.slack_y" valueReference="102" description="Sway demand the allocation could not give" causality="output" variability="discrete">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.slack_n" valueReference="103" description="Yaw moment demand the allocation could not give" causality="output" variability="discrete">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="alloc.iterations" valueReference="104" description="Active-set iterations of the last allocation" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="hp.active" valueReference="105" description="Heading priority is shaping the allocation (position residual, no yaw residual)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.prop" valueReference="106" description="A main propeller at its thrust limit" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.bow" valueReference="107" description="A bow thruster at its thrust limit" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sat.stern" valueReference="108" description="A stern thruster at its thrust limit" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="ctrl.samples" valueReference="109" description="Samples computed so far" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
