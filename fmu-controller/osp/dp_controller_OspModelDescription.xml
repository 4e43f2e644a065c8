<?xml version="1.0" encoding="utf-8" ?>
<!-- OSP-IS variable groups of the Pelican DP controller (dp_controller) (Open Simulation Platform
     OspModelDescription 1.0). libcosim reads it as <modelName>_OspModelDescription.xml
     beside the FMU or beside the OspSystemStructure.xml; `cargo xtask package`
     writes it into target/fmu/ beside dp_controller.fmu, and dp-master reads it for
     VariableGroupConnections. Groups connect in order: nested groups by their
     position, variables by their position. Group names are unique in the file,
     nested ones included: libcosim finds a nested group by its name. The plant's "sensors" and
     "pitch commands" groups match the controller's; every ref is a variable of
     the FMU with this unit (tested: tests/tests/osp.rs). -->
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
    <UnitDefinitions>
        <Unit name="m">
            <BaseUnit kg="0" m="1" s="0" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="m/s">
            <BaseUnit kg="0" m="1" s="-1" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="rad">
            <BaseUnit kg="0" m="0" s="0" A="0" K="0" mol="0" cd="0" rad="1" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="N">
            <BaseUnit kg="1" m="1" s="-2" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="N.m">
            <BaseUnit kg="1" m="2" s="-2" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="1">
            <BaseUnit kg="0" m="0" s="0" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
    </UnitDefinitions>
    <VariableGroups>
        <Generic name="sensors">
            <LinearDisplacement name="position reference">
                <Variable ref="sensor.pos_x" unit="m"/>
                <Variable ref="sensor.pos_y" unit="m"/>
            </LinearDisplacement>
            <AngularDisplacement name="gyro compass">
                <Variable ref="sensor.heading" unit="rad"/>
            </AngularDisplacement>
            <Generic name="wind sensor">
                <Variable ref="sensor.wind_speed" unit="m/s"/>
                <Variable ref="sensor.wind_dir" unit="rad"/>
            </Generic>
        </Generic>
        <Generic name="pitch commands">
            <Variable ref="cmd.pd_prop_1" unit="1"/>
            <Variable ref="cmd.pd_prop_2" unit="1"/>
            <Variable ref="cmd.pd_bow_1" unit="1"/>
            <Variable ref="cmd.pd_bow_2" unit="1"/>
            <Variable ref="cmd.pd_bow_3" unit="1"/>
            <Variable ref="cmd.pd_stern_1" unit="1"/>
            <Variable ref="cmd.pd_stern_2" unit="1"/>
        </Generic>
        <LinearDisplacement name="reference position">
            <Variable ref="ref.north" unit="m"/>
            <Variable ref="ref.east" unit="m"/>
        </LinearDisplacement>
        <AngularDisplacement name="reference heading">
            <Variable ref="ref.heading" unit="rad"/>
        </AngularDisplacement>
        <Force name="force demand">
            <Variable ref="demand.fx" unit="N"/>
            <Variable ref="demand.fy" unit="N"/>
        </Force>
        <Torque name="moment demand">
            <Variable ref="demand.mz" unit="N.m"/>
        </Torque>
    </VariableGroups>
</OspModelDescription>
