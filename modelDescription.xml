<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="tmf_ref24" guid="{06d6dbb9-6e0f-0953-2798-ae303b1f892c}" description="Thruster Management Function for layout &apos;ref24&apos; (24 thrusters): wrench allocation and pulse modulation" generationTool="tmf 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="tmf" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.s"><BaseUnit kg="1" m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="us"><BaseUnit s="1" factor="0.000001"/></Unit>
    <Unit name="rad"><BaseUnit/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Allocator">
      <Enumeration>
        <Item name="pinv" value="1" description="PI of thesis section 2.3"/>
        <Item name="pinv_shift" value="2" description="PI1 of thesis section 2.3"/>
        <Item name="pinv_double" value="3" description="PI2 of thesis section 2.3"/>
        <Item name="ipi" value="4" description="IPI of thesis section 2.3"/>
        <Item name="lp" value="5" description="LP1 of thesis section 2.3"/>
        <Item name="lp_round" value="6" description="LP2 of thesis section 2.3"/>
        <Item name="lp_counter" value="7" description="LP3 of thesis section 2.3"/>
        <Item name="milp" value="8" description="MILP1 of thesis section 2.3"/>
        <Item name="milp_band" value="9" description="MILP2 of thesis section 2.3"/>
        <Item name="milp_tol" value="10" description="MILP3 of thesis section 2.3"/>
        <Item name="qp" value="11" description="QP of thesis section 2.3"/>
        <Item name="thr_force_mapping" value="12" description="Basilisk&apos;s thrForceMapping (memo 000): torque only, the force is ignored"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Modulator">
      <Enumeration>
        <Item name="ideal" value="1" description="no modulation: the assignment is the delivered thrust"/>
        <Item name="bang_bang" value="2" description="full-interval firing above u_cut (eq. 2.49)"/>
        <Item name="pwm" value="3" description="centred pulse of whole PWM slots (eqs. 2.50-2.54)"/>
        <Item name="pwpf" value="4" description="pulse-width pulse-frequency modulator (section 2.4.3)"/>
        <Item name="sigma_delta" value="5" description="first-order sigma-delta modulator (section 2.4.4)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Control ticks and other events of the simulation"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stepSize="0.003"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="u_max" valueReference="0" description="Nominal thrust of every thruster" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="10"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="t_mib" valueReference="1" description="Minimal valve-open time (minimum impulse bit)" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0.015"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="f_ctrl" valueReference="2" description="Control (allocation) frequency" causality="parameter" variability="fixed" initial="exact"><Real unit="Hz" start="3.3333333333333335"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="f_pwm" valueReference="3" description="PWM slot frequency, a whole multiple of f_ctrl (eq. 2.52)" causality="parameter" variability="fixed" initial="exact"><Real unit="Hz" start="333.3333333333333"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="allocator" valueReference="4" description="Allocation method (thesis section 2.3)" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Allocator" start="8"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="modulator" valueReference="5" description="Modulator (thesis section 2.4)" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Modulator" start="3"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="k1" valueReference="6" description="Fuel weight k1 per newton of thrust (eqs. 2.12, 2.16)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="k2" valueReference="7" description="MILP weight k2 per active thruster (eq. 2.16)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="qp_k" valueReference="8" description="QP fuel weight k (eq. 2.41)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="qp_w_Fx" valueReference="9" description="QP wrench weight W for Fx (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="qp_w_Fy" valueReference="10" description="QP wrench weight W for Fy (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="qp_w_Fz" valueReference="11" description="QP wrench weight W for Fz (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="qp_w_Tx" valueReference="12" description="QP wrench weight W for Tx (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="qp_w_Ty" valueReference="13" description="QP wrench weight W for Ty (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="qp_w_Tz" valueReference="14" description="QP wrench weight W for Tz (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="milp_tol_force" valueReference="15" description="MILP3 tolerated force deviation (eq. 2.19)" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="0.1"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="milp_tol_torque" valueReference="16" description="MILP3 tolerated torque deviation (eq. 2.19)" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m" start="0.1"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="c_num_fraction" valueReference="17" description="c_num of the big-M flags as a fraction of u_disc (eq. 2.23)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="u_cut" valueReference="18" description="Bang-bang cut-off u_cut (eq. 2.49)" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="r_min" valueReference="19" description="PWPF minimal input r_min as a fraction of u_max (eq. 2.64)" causality="parameter" variability="fixed" initial="exact"><Real start="0.1"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="milp_node_limit" valueReference="20" description="MILP work bound in node LPs per solve, 0 = unlimited (exact); when reached, the best assignment found so far is used (status 5 suboptimal)" causality="parameter" variability="fixed" initial="exact"><Integer start="0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="control_axes[1,1]" valueReference="21" description="thr_force_mapping control axis 1 ([C] row 1, memo eq. 1), body x component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="control_axes[1,2]" valueReference="22" description="thr_force_mapping control axis 1 ([C] row 1, memo eq. 1), body y component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="control_axes[1,3]" valueReference="23" description="thr_force_mapping control axis 1 ([C] row 1, memo eq. 1), body z component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="control_axes[2,1]" valueReference="24" description="thr_force_mapping control axis 2 ([C] row 2, memo eq. 1), body x component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="control_axes[2,2]" valueReference="25" description="thr_force_mapping control axis 2 ([C] row 2, memo eq. 1), body y component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="control_axes[2,3]" valueReference="26" description="thr_force_mapping control axis 2 ([C] row 2, memo eq. 1), body z component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="control_axes[3,1]" valueReference="27" description="thr_force_mapping control axis 3 ([C] row 3, memo eq. 1), body x component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="control_axes[3,2]" valueReference="28" description="thr_force_mapping control axis 3 ([C] row 3, memo eq. 1), body y component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="control_axes[3,3]" valueReference="29" description="thr_force_mapping control axis 3 ([C] row 3, memo eq. 1), body z component; unit orthogonal rows first, unused rows zero" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="thr_force_sign" valueReference="30" description="thr_force_mapping thrForceSign: +1 on-pulsing, -1 off-pulsing (memo section 1.4)" causality="parameter" variability="fixed" initial="exact"><Integer start="1"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="use_2nd_loop" valueReference="31" description="thr_force_mapping use2ndLoop: map again onto the used thrusters (memo section 1.3)" causality="parameter" variability="fixed" initial="exact"><Boolean start="false"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="ang_err_thresh" valueReference="32" description="thr_force_mapping angErrThresh: torque angle error above which saturated forces are scaled (memo section 1.5)" causality="parameter" variability="fixed" initial="exact"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="epsilon" valueReference="33" description="thr_force_mapping epsilon: smallest det([CD][CD]^T) inverted (memo eqs. 22-25)" causality="parameter" variability="fixed" initial="exact"><Real start="0.000515"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="Fx" valueReference="34" description="Commanded force Fx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="Fy" valueReference="35" description="Commanded force Fy, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="Fz" valueReference="36" description="Commanded force Fz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="Tx" valueReference="37" description="Commanded torque Tx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="Ty" valueReference="38" description="Commanded torque Ty, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="Tz" valueReference="39" description="Commanded torque Tz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="com_x" valueReference="40" description="Centre of mass x, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="com_y" valueReference="41" description="Centre of mass y, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="com_z" valueReference="42" description="Centre of mass z, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="applied_Fx" valueReference="43" description="Mean applied Fx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="applied_Fy" valueReference="44" description="Mean applied Fy over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="applied_Fz" valueReference="45" description="Mean applied Fz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="applied_Tx" valueReference="46" description="Mean applied Tx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="applied_Ty" valueReference="47" description="Mean applied Ty over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="applied_Tz" valueReference="48" description="Mean applied Tz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="planned_Fx" valueReference="49" description="Mean Fx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="planned_Fy" valueReference="50" description="Mean Fy the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="planned_Fz" valueReference="51" description="Mean Fz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="planned_Tx" valueReference="52" description="Mean Tx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="planned_Ty" valueReference="53" description="Mean Ty the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="planned_Tz" valueReference="54" description="Mean Tz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="fuel" valueReference="55" description="Total impulse of all thrusters" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="n_on" valueReference="56" description="Number of open valves just before the communication point" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="valve_openings" valueReference="57" description="Cumulative off-to-on valve switches, all thrusters" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="status" valueReference="58" description="Allocation status: 0 ok, 1 dead-zone corrected, 2 outside envelope, 3 invalid input, 4 solver fallback, 5 suboptimal (milp_node_limit reached)" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="solve_time_us" valueReference="59" description="Wall-clock time of the current interval&apos;s allocation (not deterministic)" causality="output" variability="discrete" initial="calculated"><Real unit="us"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="thruster[1].available" valueReference="60" description="T1 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="thruster[1].on" valueReference="61" description="T1 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="thruster[1].thrust" valueReference="62" description="T1 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="thruster[1].assigned" valueReference="63" description="T1 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="thruster[1].impulse" valueReference="64" description="T1 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="thruster[2].available" valueReference="65" description="T2 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="thruster[2].on" valueReference="66" description="T2 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="thruster[2].thrust" valueReference="67" description="T2 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="thruster[2].assigned" valueReference="68" description="T2 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="thruster[2].impulse" valueReference="69" description="T2 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="thruster[3].available" valueReference="70" description="T3 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="thruster[3].on" valueReference="71" description="T3 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="thruster[3].thrust" valueReference="72" description="T3 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="thruster[3].assigned" valueReference="73" description="T3 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="thruster[3].impulse" valueReference="74" description="T3 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="thruster[4].available" valueReference="75" description="T4 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="thruster[4].on" valueReference="76" description="T4 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="thruster[4].thrust" valueReference="77" description="T4 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="thruster[4].assigned" valueReference="78" description="T4 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="thruster[4].impulse" valueReference="79" description="T4 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="thruster[5].available" valueReference="80" description="T5 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="thruster[5].on" valueReference="81" description="T5 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="thruster[5].thrust" valueReference="82" description="T5 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="thruster[5].assigned" valueReference="83" description="T5 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="thruster[5].impulse" valueReference="84" description="T5 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="thruster[6].available" valueReference="85" description="T6 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="thruster[6].on" valueReference="86" description="T6 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="thruster[6].thrust" valueReference="87" description="T6 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="thruster[6].assigned" valueReference="88" description="T6 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="thruster[6].impulse" valueReference="89" description="T6 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="thruster[7].available" valueReference="90" description="T7 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="thruster[7].on" valueReference="91" description="T7 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="thruster[7].thrust" valueReference="92" description="T7 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="thruster[7].assigned" valueReference="93" description="T7 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="thruster[7].impulse" valueReference="94" description="T7 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="thruster[8].available" valueReference="95" description="T8 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="thruster[8].on" valueReference="96" description="T8 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="thruster[8].thrust" valueReference="97" description="T8 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="thruster[8].assigned" valueReference="98" description="T8 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="thruster[8].impulse" valueReference="99" description="T8 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="thruster[9].available" valueReference="100" description="T9 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="thruster[9].on" valueReference="101" description="T9 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="thruster[9].thrust" valueReference="102" description="T9 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="thruster[9].assigned" valueReference="103" description="T9 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="thruster[9].impulse" valueReference="104" description="T9 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="thruster[10].available" valueReference="105" description="T10 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="thruster[10].on" valueReference="106" description="T10 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="thruster[10].thrust" valueReference="107" description="T10 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="thruster[10].assigned" valueReference="108" description="T10 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="thruster[10].impulse" valueReference="109" description="T10 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="thruster[11].available" valueReference="110" description="T11 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="thruster[11].on" valueReference="111" description="T11 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="thruster[11].thrust" valueReference="112" description="T11 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="thruster[11].assigned" valueReference="113" description="T11 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="thruster[11].impulse" valueReference="114" description="T11 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="thruster[12].available" valueReference="115" description="T12 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="thruster[12].on" valueReference="116" description="T12 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="thruster[12].thrust" valueReference="117" description="T12 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 119 --><ScalarVariable name="thruster[12].assigned" valueReference="118" description="T12 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 120 --><ScalarVariable name="thruster[12].impulse" valueReference="119" description="T12 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 121 --><ScalarVariable name="thruster[13].available" valueReference="120" description="T13 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 122 --><ScalarVariable name="thruster[13].on" valueReference="121" description="T13 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 123 --><ScalarVariable name="thruster[13].thrust" valueReference="122" description="T13 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 124 --><ScalarVariable name="thruster[13].assigned" valueReference="123" description="T13 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 125 --><ScalarVariable name="thruster[13].impulse" valueReference="124" description="T13 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 126 --><ScalarVariable name="thruster[14].available" valueReference="125" description="T14 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 127 --><ScalarVariable name="thruster[14].on" valueReference="126" description="T14 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 128 --><ScalarVariable name="thruster[14].thrust" valueReference="127" description="T14 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 129 --><ScalarVariable name="thruster[14].assigned" valueReference="128" description="T14 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 130 --><ScalarVariable name="thruster[14].impulse" valueReference="129" description="T14 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 131 --><ScalarVariable name="thruster[15].available" valueReference="130" description="T15 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 132 --><ScalarVariable name="thruster[15].on" valueReference="131" description="T15 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 133 --><ScalarVariable name="thruster[15].thrust" valueReference="132" description="T15 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 134 --><ScalarVariable name="thruster[15].assigned" valueReference="133" description="T15 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 135 --><ScalarVariable name="thruster[15].impulse" valueReference="134" description="T15 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 136 --><ScalarVariable name="thruster[16].available" valueReference="135" description="T16 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 137 --><ScalarVariable name="thruster[16].on" valueReference="136" description="T16 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 138 --><ScalarVariable name="thruster[16].thrust" valueReference="137" description="T16 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 139 --><ScalarVariable name="thruster[16].assigned" valueReference="138" description="T16 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 140 --><ScalarVariable name="thruster[16].impulse" valueReference="139" description="T16 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 141 --><ScalarVariable name="thruster[17].available" valueReference="140" description="T17 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 142 --><ScalarVariable name="thruster[17].on" valueReference="141" description="T17 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 143 --><ScalarVariable name="thruster[17].thrust" valueReference="142" description="T17 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 144 --><ScalarVariable name="thruster[17].assigned" valueReference="143" description="T17 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 145 --><ScalarVariable name="thruster[17].impulse" valueReference="144" description="T17 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 146 --><ScalarVariable name="thruster[18].available" valueReference="145" description="T18 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 147 --><ScalarVariable name="thruster[18].on" valueReference="146" description="T18 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 148 --><ScalarVariable name="thruster[18].thrust" valueReference="147" description="T18 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 149 --><ScalarVariable name="thruster[18].assigned" valueReference="148" description="T18 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 150 --><ScalarVariable name="thruster[18].impulse" valueReference="149" description="T18 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 151 --><ScalarVariable name="thruster[19].available" valueReference="150" description="T19 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 152 --><ScalarVariable name="thruster[19].on" valueReference="151" description="T19 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 153 --><ScalarVariable name="thruster[19].thrust" valueReference="152" description="T19 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 154 --><ScalarVariable name="thruster[19].assigned" valueReference="153" description="T19 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 155 --><ScalarVariable name="thruster[19].impulse" valueReference="154" description="T19 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 156 --><ScalarVariable name="thruster[20].available" valueReference="155" description="T20 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 157 --><ScalarVariable name="thruster[20].on" valueReference="156" description="T20 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 158 --><ScalarVariable name="thruster[20].thrust" valueReference="157" description="T20 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 159 --><ScalarVariable name="thruster[20].assigned" valueReference="158" description="T20 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 160 --><ScalarVariable name="thruster[20].impulse" valueReference="159" description="T20 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 161 --><ScalarVariable name="thruster[21].available" valueReference="160" description="T21 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 162 --><ScalarVariable name="thruster[21].on" valueReference="161" description="T21 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 163 --><ScalarVariable name="thruster[21].thrust" valueReference="162" description="T21 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 164 --><ScalarVariable name="thruster[21].assigned" valueReference="163" description="T21 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 165 --><ScalarVariable name="thruster[21].impulse" valueReference="164" description="T21 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 166 --><ScalarVariable name="thruster[22].available" valueReference="165" description="T22 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 167 --><ScalarVariable name="thruster[22].on" valueReference="166" description="T22 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 168 --><ScalarVariable name="thruster[22].thrust" valueReference="167" description="T22 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 169 --><ScalarVariable name="thruster[22].assigned" valueReference="168" description="T22 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 170 --><ScalarVariable name="thruster[22].impulse" valueReference="169" description="T22 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 171 --><ScalarVariable name="thruster[23].available" valueReference="170" description="T23 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 172 --><ScalarVariable name="thruster[23].on" valueReference="171" description="T23 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 173 --><ScalarVariable name="thruster[23].thrust" valueReference="172" description="T23 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 174 --><ScalarVariable name="thruster[23].assigned" valueReference="173" description="T23 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 175 --><ScalarVariable name="thruster[23].impulse" valueReference="174" description="T23 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 176 --><ScalarVariable name="thruster[24].available" valueReference="175" description="T24 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 177 --><ScalarVariable name="thruster[24].on" valueReference="176" description="T24 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 178 --><ScalarVariable name="thruster[24].thrust" valueReference="177" description="T24 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 179 --><ScalarVariable name="thruster[24].assigned" valueReference="178" description="T24 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 180 --><ScalarVariable name="thruster[24].impulse" valueReference="179" description="T24 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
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
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="172" dependencies=""/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies=""/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="177" dependencies=""/>
      <Unknown index="178" dependencies=""/>
      <Unknown index="179" dependencies=""/>
      <Unknown index="180" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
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
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="172" dependencies=""/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies=""/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="177" dependencies=""/>
      <Unknown index="178" dependencies=""/>
      <Unknown index="179" dependencies=""/>
      <Unknown index="180" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
