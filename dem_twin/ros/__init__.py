"""The ROS 2 adapter: the only layer that imports rclpy or dem_msgs."""
