# Source this file (bash) for a shell with rot_convert's environment: the project's .venv and
# colcon's install space, so `python -m rot_convert`, `rot-convert` and
# `from rot_convert_interfaces.srv import ConvertRotation` work. Run scripts/setup once first.
_rot_convert_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$_rot_convert_root/.venv/bin/activate"
# shellcheck disable=SC1091
source "$_rot_convert_root/install/setup.bash"
# Only these two tools go on PATH (in the venv's bin/): lib/rot_convert also holds `echo` (for
# `ros2 run rot_convert echo`), which must not shadow /bin/echo for xargs, env or subprocesses.
for _tool in rot-convert converter; do
  ln -sfn "$_rot_convert_root/install/rot_convert/lib/rot_convert/$_tool" \
    "$_rot_convert_root/.venv/bin/$_tool"
done
unset _tool
unset _rot_convert_root
