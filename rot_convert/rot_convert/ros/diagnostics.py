"""
The converter node's counters and its ``/diagnostics`` status.

Counters are plain attributes bumped on the hot path; the status is built from them about once a
second. Reasons are kept as the exception that carried them and turned into text only here.

Published counts are derived, not counted per message: every converted message is offered to
every output (the outputs are fixed at start-up), so ``published = converted - skipped``, with
``converted`` summed over the inputs.

"""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

#: Seconds between two /diagnostics reports.
PERIOD = 1.0


class InputStats:
    """Counters of one input topic, and the latest rejection (exception or None)."""

    __slots__ = ('topic', 'received', 'converted', 'rejected', 'last_rejection')

    def __init__(self, topic):
        self.topic = topic
        self.received = 0
        self.converted = 0
        self.rejected = 0
        self.last_rejection = None


class OutputStats:
    """Counters of one output topic, and the latest skip reason (exception or None)."""

    __slots__ = ('topic', 'skipped', 'last_skip')

    def __init__(self, topic):
        self.topic = topic
        self.skipped = 0
        self.last_skip = None


class RefusalStats:
    """Refused run-time parameter changes: how many, and the latest reason (text)."""

    __slots__ = ('refused', 'last_refusal')

    def __init__(self):
        self.refused = 0
        self.last_refusal = ''

    def count(self, reason):
        """Count one refused change for `reason`."""
        self.refused += 1
        self.last_refusal = reason


def _reason(exc):
    return '' if exc is None else str(exc) or repr(exc)


class Reporter:
    """
    Build the node's DiagnosticArray from its counters.

    One status, named ``<node name>: converter`` with ``hardware_id`` the node's full name:
    level WARN when messages were rejected or outputs skipped since the last report (the message
    says how many and the latest reason), OK otherwise. Keys: ``in/<name> received``,
    ``converted``, ``rejected`` and ``last rejection``; ``out/<name> published``, ``skipped``
    and ``last skip`` (totals since start, reasons the latest); ``parameter changes refused``
    and ``last refused change`` (a refused ``ros2 param set``: total since start, the latest
    reason; a refusal since the last report also makes the level WARN); ``euler_convention``,
    ``input_degrees``, ``output_degrees``, ``continuous``.

    """

    def __init__(self, name, full_name, inputs, outputs, refusals=None):
        self._name = f'{name}: converter'
        self._full_name = full_name
        self._inputs = dict(inputs)
        self._outputs = dict(outputs)
        self._refusals = RefusalStats() if refusals is None else refusals
        self._reported = {}  # stats object -> its rejected/skipped count at the last report

    def _new(self, stats, count):
        """Return how much `count` of `stats` grew since the last report, and remember it."""
        new = count - self._reported.get(stats, 0)
        self._reported[stats] = count
        return new

    def status(self, settings):
        """Return the DiagnosticStatus of now."""
        values = []
        converted = sum(s.converted for s in self._inputs.values())
        new_rejected = new_skipped = 0
        latest = []
        for name, s in self._inputs.items():
            values += [KeyValue(key=f'in/{name} received', value=str(s.received)),
                       KeyValue(key=f'in/{name} converted', value=str(s.converted)),
                       KeyValue(key=f'in/{name} rejected', value=str(s.rejected)),
                       KeyValue(key=f'in/{name} last rejection',
                                value=_reason(s.last_rejection))]
            new = self._new(s, s.rejected)
            if new:
                new_rejected += new
                latest.append(f'{s.topic}: {_reason(s.last_rejection)}')
        for name, s in self._outputs.items():
            values += [KeyValue(key=f'out/{name} published', value=str(converted - s.skipped)),
                       KeyValue(key=f'out/{name} skipped', value=str(s.skipped)),
                       KeyValue(key=f'out/{name} last skip', value=_reason(s.last_skip))]
            new = self._new(s, s.skipped)
            if new:
                new_skipped += new
                latest.append(f'{s.topic}: {_reason(s.last_skip)}')
        refusals = self._refusals
        new_refused = self._new(refusals, refusals.refused)
        if new_refused:
            latest.append(f'parameter change refused: {refusals.last_refusal}')
        values += [KeyValue(key='parameter changes refused', value=str(refusals.refused)),
                   KeyValue(key='last refused change', value=refusals.last_refusal),
                   KeyValue(key='euler_convention', value=settings.euler_convention),
                   KeyValue(key='input_degrees', value=str(settings.input_degrees).lower()),
                   KeyValue(key='output_degrees', value=str(settings.output_degrees).lower()),
                   KeyValue(key='continuous', value=str(settings.continuous).lower())]
        if latest:
            level = DiagnosticStatus.WARN
            message = (f'{new_rejected} message(s) rejected, {new_skipped} output(s) skipped'
                       + (f', {new_refused} parameter change(s) refused' if new_refused else '')
                       + f' in the last {PERIOD:g} s; latest: ' + '; '.join(latest))
        else:
            level, message = DiagnosticStatus.OK, 'converting'
        return DiagnosticStatus(level=level, name=self._name, hardware_id=self._full_name,
                                message=message, values=values)

    def array(self, settings, stamp):
        """Return the DiagnosticArray to publish, stamped `stamp`."""
        array = DiagnosticArray(status=[self.status(settings)])
        array.header.stamp = stamp
        return array
