"""
Helpers shared by rot_convert's tests and benchmarks (test-only; not part of the library API).

Importing this package or any of its modules needs neither rclpy nor scipy: modules that use them
import them inside their functions.
"""
