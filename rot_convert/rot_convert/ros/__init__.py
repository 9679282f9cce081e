"""Everything of rot_convert that imports rclpy: message adapters and the converter node."""
