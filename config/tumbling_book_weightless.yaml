# The tossed book of system_files/tumbling_book.yaml without gravity and without the throw, so that it turns in place
# in front of rviz's camera (docs/images/tumbling_book_rviz.png): roslaunch lagrangian_sim system.launch
# file:=package://lagrangian_sim/system_files/tumbling_book.yaml config:=$(rospack find
# lagrangian_sim)/config/tumbling_book_weightless.yaml rviz:=true rviz_config:=$(rospack find
# lagrangian_sim)/config/tumbling_book.rviz
g: 0.0
initial_velocity: [0.0, 0.0, 0.0, 6.000656662198243, 0.021393399884204495, -0.026407166828559092]
