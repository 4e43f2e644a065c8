<?xml version="1.0" encoding="utf-8"?>
<!-- The paper's storm (scenarios/storm.toml) as an Open Simulation Platform
     system structure: runs in libcosim (`cosim run OspSystemStructure.xml`,
     or libcosimpy's CosimExecution.from_osp_config_file) and in this master
     (`dp-master run scenarios/osp/OspSystemStructure.xml`, or
     `system = "osp/OspSystemStructure.xml"` in a scenario). Initial values are
     SI (m, s, rad, m/s), as OSP takes them: 45 kt = 23.15 m/s, 330 deg =
     5.7596 rad. Package the FMUs first (`cargo xtask package`). The same
     system with every connection written out: `dp-master export-osp
     scenarios/storm.toml OspSystemStructure.xml`; tests/tests/osp.rs checks
     the two are the same system. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <EndTime>3600.0</EndTime>
    <BaseStepSize>0.1</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="plant" source="../../target/fmu/dp_plant.fmu" stepSize="0.1">
            <InitialValues>
                <InitialValue variable="env.current_dir"><Real value="3.665191429188092"/></InitialValue>
                <InitialValue variable="env.current_speed"><Real value="1.028888888888889"/></InitialValue>
                <InitialValue variable="env.hs"><Real value="4.9"/></InitialValue>
                <InitialValue variable="env.t_mean"><Real value="12.0"/></InitialValue>
                <InitialValue variable="env.wave_dir"><Real value="2.6179938779914944"/></InitialValue>
                <InitialValue variable="env.wind_dir"><Real value="2.6179938779914944"/></InitialValue>
                <InitialValue variable="env.wind_dir_var"><Real value="0.3490658503988659"/></InitialValue>
                <InitialValue variable="env.wind_speed"><Real value="23.150000000000002"/></InitialValue>
                <InitialValue variable="init.heading"><Real value="5.759586531581287"/></InitialValue>
                <InitialValue variable="init.pd_bow_1"><Real value="0.6139718"/></InitialValue>
                <InitialValue variable="init.pd_bow_2"><Real value="0.6139718"/></InitialValue>
                <InitialValue variable="init.pd_bow_3"><Real value="0.6139718"/></InitialValue>
                <InitialValue variable="init.pd_prop_1"><Real value="0.6768877"/></InitialValue>
                <InitialValue variable="init.pd_prop_2"><Real value="0.6768877"/></InitialValue>
                <InitialValue variable="init.pd_stern_1"><Real value="0.8565342"/></InitialValue>
                <InitialValue variable="init.pd_stern_2"><Real value="0.8565342"/></InitialValue>
                <InitialValue variable="seed"><Integer value="1"/></InitialValue>
                <InitialValue variable="site.water_depth"><Real value="100.0"/></InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="controller" source="../../target/fmu/dp_controller.fmu" stepSize="0.5">
            <InitialValues>
                <InitialValue variable="alloc.loss_bow"><Real value="0.09935557"/></InitialValue>
                <InitialValue variable="alloc.loss_prop"><Real value="0.1308707"/></InitialValue>
                <InitialValue variable="alloc.loss_stern"><Real value="0.2773504"/></InitialValue>
                <InitialValue variable="init.integral_psi"><Real value="1984668.0"/></InitialValue>
                <InitialValue variable="init.integral_x"><Real value="119841.7"/></InitialValue>
                <InitialValue variable="init.integral_y"><Real value="417109.2"/></InitialValue>
                <InitialValue variable="ref.heading"><Real value="5.759586531581287"/></InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <!-- By OSP-IS variable groups (target/fmu/dp_plant_OspModelDescription.xml and
             dp_controller_OspModelDescription.xml, written by `cargo xtask package`):
             the five sensor signals and the seven pitch commands. -->
        <VariableGroupConnection>
            <VariableGroup simulator="plant" name="sensors"/>
            <VariableGroup simulator="controller" name="sensors"/>
        </VariableGroupConnection>
        <VariableGroupConnection>
            <VariableGroup simulator="controller" name="pitch commands"/>
            <VariableGroup simulator="plant" name="pitch commands"/>
        </VariableGroupConnection>
    </Connections>
</OspSystemStructure>
