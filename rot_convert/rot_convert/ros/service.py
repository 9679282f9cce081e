"""
The ``~/convert`` service (rot_convert_interfaces/srv/ConvertRotation): a thin wrapper of the core.

Same representations, conventions, degrees, ranges and error messages as ``rot_convert.convert``;
an empty convention in the request means the node's ``euler_convention``. A request the command
line refuses is refused here with the same reason (:func:`rot_convert.request.check_request`:
an unknown representation or convention, a convention given for a representation that is not
euler). A bad request gets ``success = False`` and the reason; nothing a request contains raises
out of the handler.

Units: the request's one ``degrees`` field applies to the angles of both the request and the
response, as it always did; the node's ``input_degrees`` / ``output_degrees`` parameters are the
topics' and do not apply here. The .srv is unchanged on purpose: a new field would change the
type's RIHS01 hash and its wire layout, and clients built against the old definition would stop
being understood. A caller that wants mixed units converts through the (unitless) quaternion:
two calls, or the ``quaternion`` of the first response.

"""

from rot_convert import ConversionError, convert, is_gimbal_lock, to_quaternion
from rot_convert.request import check_request, RequestError
from rot_convert.ros.messages import fill_quaternion


def answer(request, response, settings, logger):
    """Fill and return `response` for `request`, with the node's `settings`; never raises."""
    try:
        values = list(request.values)
        from_repr = request.from_representation
        to_repr = request.to_representation
        from_conv, to_conv = check_request(from_repr, to_repr, request.from_convention,
                                           request.to_convention)
        from_conv = from_conv or settings.euler_convention
        to_conv = to_conv or settings.euler_convention
        degrees = bool(request.degrees)
        out = convert(values, from_repr, to_repr, from_convention=from_conv,
                      to_convention=to_conv, degrees=degrees)
        q = to_quaternion(values, from_repr, convention=from_conv, degrees=degrees)
        lock = to_repr == 'euler' and bool(is_gimbal_lock(out, to_conv, degrees=degrees))
    except (ConversionError, RequestError) as exc:
        response.success = False
        response.message = str(exc)
        return response
    except Exception as exc:  # noqa: BLE001 - the service must keep serving
        logger.error(f'unexpected error converting {request}: {exc!r}')
        response.success = False
        response.message = f'internal error: {exc!r}'
        return response
    response.values = [float(v) for v in out]
    fill_quaternion(response.quaternion, q)
    response.gimbal_lock = lock
    response.success = True
    if lock:
        response.message = (
            f'gimbal lock: the middle angle of {to_conv} is at its lock, so only the sum or '
            'difference of the first and third angles is determined')
    return response
