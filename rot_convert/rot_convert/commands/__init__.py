"""
The commands of ``rot-convert``, one module each; :mod:`rot_convert.cli` dispatches to them.

``convert`` (``rot-convert FROM TO ...``, no ROS), ``echo`` (``rot-convert echo``, a live
topic), and ``toolkit``, what they and ``rot-convert bag`` (:mod:`rot_convert.bag.command`, with
the rest of the bag code) share: exit codes, output options, number formatting, the handling of
Ctrl-C and of a closed standard output.

"""
