# Source this (bash) to run ROS commands against the workspace: the Debian interpreter first on
# PATH (pyenv's python3 cannot see Debian's ROS modules), logs under .ws/ros_home, loopback only.
_minitask5_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PYENV_VERSION=system
export PATH="/usr/bin:/bin:$PATH"
export ROS_HOME="${ROS_HOME:-$_minitask5_repo/.ws/ros_home}"
export ROS_IP="${ROS_IP:-127.0.0.1}"
export ROS_PYTHON_VERSION=3
_minitask5_u=$(set +o | grep nounset)
set +u
# A workspace sourced before (the navigation stack built from source, say) is kept: --extend
_minitask5_extend=""
if [ -n "${ROS_PACKAGE_PATH:-}" ] && [[ ":$ROS_PACKAGE_PATH:" != *":$_minitask5_repo/.ws/src:"* ]]; then
  _minitask5_extend="--extend"
fi
# shellcheck disable=SC1091
source "$_minitask5_repo/.ws/devel/setup.bash" $_minitask5_extend
eval "$_minitask5_u"
unset _minitask5_u _minitask5_repo _minitask5_extend
