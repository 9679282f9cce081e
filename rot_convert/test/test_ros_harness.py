"""
The test harness's own service call (rot_convert.testing.processes.RosHarness.call).

A second node in this process serves a stand-in ConvertRotation service on its own executor
thread. Its first answer comes after the caller's timeout, as if Fast DDS had dropped it.
"""

import threading
import time

import pytest
from rot_convert.testing.processes import RosHarness
from rot_convert_interfaces.srv import ConvertRotation

pytestmark = pytest.mark.ros


@pytest.fixture
def slow_first_answer(rclpy_context):
    """Serve ~/slow: success and 'call N'; the first call after 1.5 s, later ones at once."""
    from rclpy.executors import SingleThreadedExecutor

    server = RosHarness(rclpy_context, name='slow_server',
                        executor=SingleThreadedExecutor(context=rclpy_context))
    calls = []

    def answer(request, response):
        calls.append(time.monotonic())
        if len(calls) == 1:
            time.sleep(1.5)
        response.success = True
        response.message = 'call %d' % len(calls)
        return response

    name = f'/{server.node.get_name()}/slow'
    server.node.create_service(ConvertRotation, name, answer)
    stop = threading.Event()
    thread = threading.Thread(target=lambda: server.spin_until(stop.is_set, 60.0), daemon=True)
    thread.start()
    yield name, calls
    stop.set()
    thread.join(5.0)
    server.close()


def test_a_call_without_an_answer_in_time_is_sent_again(ros, slow_first_answer):
    name, calls = slow_first_answer
    client = ros.node.create_client(ConvertRotation, name)
    response = ros.call(client, ConvertRotation.Request(), timeout=1.0)
    assert response is not None and response.success
    # The late answer to the first call was not taken for the second's.
    assert response.message == 'call 2'
    assert len(calls) == 2


def test_attempts_1_sends_once(ros, slow_first_answer):
    name, calls = slow_first_answer
    client = ros.node.create_client(ConvertRotation, name)
    assert ros.call(client, ConvertRotation.Request(), timeout=1.0, attempts=1) is None
    ros.spin_for(1.0)  # the late answer arrives and is dropped
    assert len(calls) == 1
