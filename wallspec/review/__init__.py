"""`wallspec review OLD NEW`: what a rule edit does to the robot, over the same worlds."""
