<?xml version="1.0" encoding="utf-8" ?>
<!-- OSP-IS variable groups of the Pelican plant (dp_plant) (Open Simulation Platform
     OspModelDescription 1.0). libcosim reads it as <modelName>_OspModelDescription.xml
     beside the FMU or beside the OspSystemStructure.xml; `cargo xtask package`
     writes it into target/fmu/ beside dp_plant.fmu, and dp-master reads it for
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
        <Unit name="rad/s">
            <BaseUnit kg="0" m="0" s="-1" A="0" K="0" mol="0" cd="0" rad="1" factor="1.0" offset="0.0"/>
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
        <LinearDisplacement name="position">
            <Variable ref="ship.north" unit="m"/>
            <Variable ref="ship.east" unit="m"/>
        </LinearDisplacement>
        <AngularDisplacement name="heading">
            <Variable ref="ship.heading" unit="rad"/>
        </AngularDisplacement>
        <LinearVelocity name="velocity">
            <Variable ref="ship.u" unit="m/s"/>
            <Variable ref="ship.v" unit="m/s"/>
        </LinearVelocity>
        <AngularVelocity name="yaw rate">
            <Variable ref="ship.r" unit="rad/s"/>
        </AngularVelocity>
        <Force name="propulsor force">
            <Variable ref="load.thrust_x" unit="N"/>
            <Variable ref="load.thrust_y" unit="N"/>
        </Force>
        <Torque name="propulsor moment">
            <Variable ref="load.thrust_n" unit="N.m"/>
        </Torque>
        <Force name="wind force">
            <Variable ref="load.wind_x" unit="N"/>
            <Variable ref="load.wind_y" unit="N"/>
        </Force>
        <Torque name="wind moment">
            <Variable ref="load.wind_n" unit="N.m"/>
        </Torque>
        <Force name="current force">
            <Variable ref="load.current_x" unit="N"/>
            <Variable ref="load.current_y" unit="N"/>
        </Force>
        <Torque name="current moment">
            <Variable ref="load.current_n" unit="N.m"/>
        </Torque>
        <Force name="wave drift force">
            <Variable ref="load.drift_x" unit="N"/>
            <Variable ref="load.drift_y" unit="N"/>
        </Force>
        <Torque name="wave drift moment">
            <Variable ref="load.drift_n" unit="N.m"/>
        </Torque>
    </VariableGroups>
</OspModelDescription>
