<launch>
  <!-- Plays a recorded run (experiment.launch record:=true writes results_dir/experiment.bag) into rviz on simulated
       time: rosbag play publishes the bag's /clock, rviz shows it with config/vcl.rviz. Start it on a master without a
       running experiment (its topics are the same names).
         roslaunch visual_collision_learning replay.launch bag:=results/latest/experiment.bag rate:=2 -->
  <arg name="bag" doc="the bag to play (absolute path, or relative to ROS_HOME, ~/.ros)"/>
  <arg name="rate" default="1" doc="playback speed factor"/>
  <arg name="start" default="0" doc="start this many seconds into the bag"/>
  <arg name="loop" default="false" doc="true: play the bag again and again"/>
  <arg name="delay" default="3" doc="seconds before playing starts, so that rviz has subscribed"/>
  <arg name="rviz" default="true"/>
  <arg name="rviz_config" default="$(find visual_collision_learning)/config/vcl.rviz"/>

  <arg name="loop_flag" value="$(eval '--loop' if str(loop).lower() in ('true', '1') else '')"/>

  <param name="/use_sim_time" value="true"/>

  <!-- Not required: when the bag ends (loop:=false) rviz stays up with the last messages; closing rviz ends the launch. -->
  <node pkg="rosbag" type="play" name="play" output="screen"
        launch-prefix="bash -c 'sleep $(arg delay) &amp;&amp; exec &quot;$0&quot; &quot;$@&quot;'"
        args="--clock -r $(arg rate) -s $(arg start) $(arg loop_flag) $(arg bag)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)" output="screen" required="true"/>
</launch>
