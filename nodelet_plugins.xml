<library path="lib/liblagrangian_sim_nodelets">
  <class name="lagrangian_sim/Simulator" type="lagrangian_sim::SimulatorNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The simulator of a built-in system (~system) or of a system file (~system_file), with the simulator nodes'
      parameters, topics and services.
    </description>
  </class>
  <class name="lagrangian_sim/CartPendulumController" type="lagrangian_sim::CartPendulumControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The cart pendulum's LQR and swing-up controller, with cart_pendulum_controller's parameters.</description>
  </class>
</library>
