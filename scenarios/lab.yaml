# A map_server map (as ROS's map_saver writes one): two rooms of a made-up lab.
image: lab.pgm
resolution: 0.1
origin: [-5.0, -2.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
