"""
Everything of rot_convert that imports rclpy: the converter node, its parts, and the demo.

One concern per module: ``topics`` (the topic table), ``messages`` (adapters and field checks),
``parameters`` (parameter records, settings validation), ``qos``, ``plan`` (the conversion
plan), ``throttle``, ``diagnostics``, ``service``, ``remaps``, ``executors`` (executor choice and
spin loop), ``lifecycle`` (start and clean stop), ``entry_points`` (the node executables),
``node`` (the thin ConverterNode), ``managed`` (its lifecycle variant) and ``demo``.
docs/node.md describes them.

"""
