<launch>
  <!-- Shows the HRP-2-class model in rviz at half-sitting.
       roslaunch humanoid_mldof display.launch [rviz:=false] -->
  <arg name="rviz" default="true"/>
  <param name="robot_description" textfile="$(find humanoid_mldof)/urdf/hrp2_class.urdf"/>
  <node pkg="joint_state_publisher" type="joint_state_publisher" name="joint_state_publisher">
    <rosparam command="load" file="$(find humanoid_mldof)/config/half_sitting.yaml"/>
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find humanoid_mldof)/config/display.rviz"/>
</launch>
