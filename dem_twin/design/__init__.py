"""Design tools: chute parts derived from a simulated flow (numpy only; no ROS, rerun or
MCAP). ``stream`` measures a transfer's stream (centreline and spread) from sampled particle
states; ``insert`` shapes a curved insert around it."""
