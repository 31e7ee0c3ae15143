<?xml version="1.0" encoding="UTF-8"?>
<!--
  SROS2 access-control policy for damper_control (policy format 0.2.0).
  Generate the enclaves' permissions with:
    ros2 security generate_artifacts -k $ROS_SECURITY_KEYSTORE -p policy.xml
  Topic names are relative to the root namespace. Each node also needs the common
  permissions of a ROS node (rosout, parameter events, its own parameter services),
  included from sros2's shipped templates.
-->
<policy version="0.2.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <enclaves>
    <enclave path="/damper_control/controller">
      <profiles>
        <profile ns="/" node="controller_node">
          <xi:include href="/opt/ros/jazzy/share/sros2/policies/common/node.xml" parse="xml"/>
          <topics subscribe="ALLOW">
            <topic>suspension/ride_height</topic>
            <topic>suspension/body_motion</topic>
            <topic>clock</topic>
          </topics>
          <topics publish="ALLOW">
            <topic>suspension/damping_cmd</topic>
            <topic>diagnostics</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/damper_control/plant">
      <profiles>
        <profile ns="/" node="plant_node">
          <xi:include href="/opt/ros/jazzy/share/sros2/policies/common/node.xml" parse="xml"/>
          <topics publish="ALLOW">
            <topic>clock</topic>
            <topic>suspension/ride_height</topic>
            <topic>suspension/body_accel</topic>
            <topic>suspension/body_motion</topic>
            <topic>diagnostics</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>suspension/damping_cmd</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/damper_control/recorder">
      <profiles>
        <profile ns="/" node="recorder_node">
          <xi:include href="/opt/ros/jazzy/share/sros2/policies/common/node.xml" parse="xml"/>
          <topics subscribe="ALLOW">
            <topic>clock</topic>
            <topic>suspension/ride_height</topic>
            <topic>suspension/damping_cmd</topic>
            <topic>suspension/body_accel</topic>
            <topic>suspension/body_motion</topic>
            <topic>diagnostics</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- A calibration tool allowed to change the controller's curve or mode at run time. -->
    <enclave path="/damper_control/tuner">
      <profiles>
        <profile ns="/" node="damper_tuner">
          <xi:include href="/opt/ros/jazzy/share/sros2/policies/common/node.xml" parse="xml"/>
          <services request="ALLOW">
            <service>controller_node/get_parameters</service>
            <service>controller_node/list_parameters</service>
            <service>controller_node/describe_parameters</service>
            <service>controller_node/get_parameter_types</service>
            <service>controller_node/set_parameters</service>
            <service>controller_node/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
