"""
The managed (lifecycle) converter, driven from this process through its lifecycle services.

The node runs as its own process (``python -m rot_convert.ros.managed``, what ``ros2 run
rot_convert managed_converter`` runs); this test is the lifecycle client, as nav2's lifecycle
manager or ``ros2 lifecycle set`` would be: ``~/change_state``, ``~/get_state`` and
``~/get_available_transitions`` (lifecycle_msgs), over real DDS. What each state must offer is
checked from outside: publishers and services in the ROS graph, messages on the wire.
"""

import math
import sys

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rot_convert.testing.processes import process_env
from rot_convert.testing.ros_messages import stamp, with_stamp
from rot_convert_interfaces.srv import ConvertRotation

pytestmark = pytest.mark.ros

NODE = '/rot_convert'
S = math.sqrt(0.5)  # yaw 90 degrees: (0, 0, S, S)
#: The state each transition the tests send ends in when it succeeds.
GOAL = {
    Transition.TRANSITION_CONFIGURE: State.PRIMARY_STATE_INACTIVE,
    Transition.TRANSITION_ACTIVATE: State.PRIMARY_STATE_ACTIVE,
    Transition.TRANSITION_DEACTIVATE: State.PRIMARY_STATE_INACTIVE,
    Transition.TRANSITION_CLEANUP: State.PRIMARY_STATE_UNCONFIGURED,
    Transition.TRANSITION_UNCONFIGURED_SHUTDOWN: State.PRIMARY_STATE_FINALIZED,
    Transition.TRANSITION_INACTIVE_SHUTDOWN: State.PRIMARY_STATE_FINALIZED,
    Transition.TRANSITION_ACTIVE_SHUTDOWN: State.PRIMARY_STATE_FINALIZED,
}


def managed_command(*ros_args):
    cmd = [sys.executable, '-m', 'rot_convert.ros.managed']
    return cmd + (['--ros-args', *ros_args] if ros_args else [])


class Lifecycle:
    """The lifecycle clients of the node under test."""

    def __init__(self, ros, process):
        self.ros, self.process = ros, process
        self.change = ros.node.create_client(ChangeState, f'{NODE}/change_state')
        self.get = ros.node.create_client(GetState, f'{NODE}/get_state')
        self.available = ros.node.create_client(GetAvailableTransitions,
                                                f'{NODE}/get_available_transitions')
        for client in (self.change, self.get, self.available):
            ros.wait_for_service(client, process)

    def state(self):
        response = self.ros.call(self.get, GetState.Request())
        assert response is not None, self.process.output()
        return response.current_state.id

    def transitions(self):
        response = self.ros.call(self.available, GetAvailableTransitions.Request())
        assert response is not None, self.process.output()
        return {t.transition.id for t in response.available_transitions}

    def change_to(self, transition_id):
        """
        Ask for a transition; return whether it succeeded.

        A transition is not sent twice. If its response is lost (see RosHarness.call), the
        node's state says whether it succeeded.
        """
        response = self.ros.call(self.change, ChangeState.Request(
            transition=Transition(id=transition_id)), attempts=1)
        if response is None:
            return self.state() == GOAL[transition_id]
        return response.success


def bool_value(flag):
    return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=flag)


def string_value(text):
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=text)


def yaw_90():
    msg = QuaternionStamped()
    msg.quaternion.z = msg.quaternion.w = S
    return msg


def converts(ros, publisher, received, timeout=10.0):
    """Publish until a message with the new stamp comes back; return it or None."""
    msg = yaw_90()
    sec = stamp(msg)
    if ros.publish_until(publisher, msg, lambda: with_stamp(received, sec), timeout):
        return with_stamp(received, sec)[0]
    return None


def stays_silent(ros, publisher, received, seconds=1.5):
    """Publish for `seconds`; return whether nothing with those stamps came back."""
    msg = yaw_90()
    sec = stamp(msg)
    ros.publish_until(publisher, msg, lambda: False, seconds)
    ros.spin_for(0.3)
    return not with_stamp(received, sec)


@pytest.fixture
def managed(ros, start_process):
    process = start_process(managed_command('-p', 'inputs:=[quaternion]',
                                            '-p', 'outputs:=[euler]'), process_env())
    return process, Lifecycle(ros, process)


def test_transitions_nav2_sends_configure_activate_deactivate_cleanup_shutdown(ros, managed):
    process, life = managed
    euler = ros.collect(Vector3Stamped, f'{NODE}/out/euler')
    publisher = ros.node.create_publisher(QuaternionStamped, f'{NODE}/in/quaternion', 10)
    convert = ros.node.create_client(ConvertRotation, f'{NODE}/convert')

    def graph():
        ros.spin_for(0.2)
        return (ros.node.count_publishers(f'{NODE}/out/euler'),
                ros.node.count_subscribers(f'{NODE}/in/quaternion'),
                convert.service_is_ready())

    assert life.state() == State.PRIMARY_STATE_UNCONFIGURED
    assert Transition.TRANSITION_CONFIGURE in life.transitions()
    assert graph() == (0, 0, False)  # unconfigured: only the parameters exist

    # nav2's lifecycle manager, start-up: configure, then activate.
    assert life.change_to(Transition.TRANSITION_CONFIGURE)
    assert life.state() == State.PRIMARY_STATE_INACTIVE
    assert ros.spin_until(lambda: graph() == (1, 1, True), 10.0), process.output()
    assert stays_silent(ros, publisher, euler), 'inactive, yet converted'
    assert life.change_to(Transition.TRANSITION_ACTIVATE)
    assert life.state() == State.PRIMARY_STATE_ACTIVE
    out = converts(ros, publisher, euler)
    assert out is not None, process.output()
    assert [out.vector.x, out.vector.y, out.vector.z] == pytest.approx([0, 0, math.pi / 2],
                                                                       abs=1e-12)

    # nav2's lifecycle manager, shut-down: deactivate, cleanup, then shutdown.
    assert life.change_to(Transition.TRANSITION_DEACTIVATE)
    assert life.state() == State.PRIMARY_STATE_INACTIVE
    assert stays_silent(ros, publisher, euler), 'deactivated, yet converted'
    assert life.change_to(Transition.TRANSITION_CLEANUP)
    assert life.state() == State.PRIMARY_STATE_UNCONFIGURED
    assert ros.spin_until(lambda: graph() == (0, 0, False), 10.0), process.output()
    assert life.change_to(Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
    assert life.state() == State.PRIMARY_STATE_FINALIZED
    assert life.transitions() == set()
    code, _ = process.stop()
    assert code == 0 and 'Traceback' not in process.output(), process.output()


def test_deactivate_keeps_the_settings_and_cleanup_configure_starts_over(ros, managed):
    process, life = managed
    euler = ros.collect(Vector3Stamped, f'{NODE}/out/euler')
    publisher = ros.node.create_publisher(QuaternionStamped, f'{NODE}/in/quaternion', 10)
    setter = ros.node.create_client(SetParameters, f'{NODE}/set_parameters')
    getter = ros.node.create_client(GetParameters, f'{NODE}/get_parameters')
    convert = ros.node.create_client(ConvertRotation, f'{NODE}/convert')

    def set_parameter(name, value):
        response = ros.call(setter, SetParameters.Request(
            parameters=[Parameter(name=name, value=value)]))
        assert response is not None, process.output()
        return response.results[0]

    # Unconfigured: parameters can be set and are checked; a refusal is said.
    assert set_parameter('output_degrees', bool_value(True)).successful
    refused = set_parameter('euler_convention', string_value('xyzzy'))
    assert not refused.successful and 'accepted: sxyz' in refused.reason
    assert life.change_to(Transition.TRANSITION_CONFIGURE)
    assert life.change_to(Transition.TRANSITION_ACTIVATE)
    out = converts(ros, publisher, euler)
    assert out is not None and out.vector.z == pytest.approx(90.0, abs=1e-9), process.output()

    assert set_parameter('euler_convention', string_value('rzyx')).successful  # while active
    assert life.change_to(Transition.TRANSITION_DEACTIVATE)
    # Inactive: the service still answers, with the settings in force.
    response = ros.call(convert, ConvertRotation.Request(
        from_representation='quaternion', values=[0.0, 0.0, S, S], to_representation='euler',
        degrees=True))
    assert response.success and list(response.values) == pytest.approx([90, 0, 0], abs=1e-9)
    assert life.change_to(Transition.TRANSITION_ACTIVATE)
    out = converts(ros, publisher, euler)  # rzyx in degrees: yaw first
    assert out is not None, process.output()
    assert [out.vector.x, out.vector.y, out.vector.z] == pytest.approx([90, 0, 0], abs=1e-9)

    # cleanup releases, a new configure reads the parameters again (they stayed).
    assert life.change_to(Transition.TRANSITION_DEACTIVATE)
    assert life.change_to(Transition.TRANSITION_CLEANUP)
    values = ros.call(getter, GetParameters.Request(
        names=['euler_convention', 'output_degrees'])).values
    assert (values[0].string_value, values[1].bool_value) == ('rzyx', True)
    assert life.change_to(Transition.TRANSITION_CONFIGURE)
    assert life.change_to(Transition.TRANSITION_ACTIVATE)
    out = converts(ros, publisher, euler)
    assert out is not None and out.vector.x == pytest.approx(90.0, abs=1e-9), process.output()
    # Shutdown straight from active (also a transition a manager may send).
    assert life.change_to(Transition.TRANSITION_ACTIVE_SHUTDOWN)
    assert life.state() == State.PRIMARY_STATE_FINALIZED
    code, _ = process.stop()
    assert code == 0 and 'Traceback' not in process.output(), process.output()


def test_a_bad_parameter_fails_configure_with_the_reason_and_the_node_stays_unconfigured(
        ros, start_process):
    process = start_process(managed_command('-p', 'outputs:=[euler, matrix]'), process_env())
    life = Lifecycle(ros, process)
    assert not life.change_to(Transition.TRANSITION_CONFIGURE)
    assert life.state() == State.PRIMARY_STATE_UNCONFIGURED
    assert process.wait_output("unknown name(s) 'matrix'", 5.0), process.output()
    assert process.running()


def test_diagnostics_while_configured(ros, managed):
    process, life = managed
    diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    assert life.change_to(Transition.TRANSITION_CONFIGURE)
    assert ros.spin_until(lambda: diagnostics, 10.0), process.output()
    keys = {v.key for v in diagnostics[-1].status[0].values}
    assert {'in/quaternion received', 'out/euler published', 'input_degrees',
            'output_degrees', 'parameter changes refused'} <= keys
