"""Numerical building blocks below the physics: in-place LU (:mod:`.linalg`), the one
ROS2 (:mod:`.ros2`) and the one RK4 (:mod:`.rk4`) of the package, and computed array
layouts (:mod:`.layout`). Nothing here knows the machine."""
