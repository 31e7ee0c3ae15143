"""Rewriting a damaged bag whole: :func:`recover_bag`."""

from __future__ import annotations

import warnings


from damper_control.bag.format import BagRecoveryWarning
from damper_control.bag.reader import BagReader
from damper_control.bag.writer import BagWriter
from damper_control.core.fileio import check_apart


def recover_bag(src, dst, *, overwrite=False) -> int:
    """Rewrite a bag, finalized or not (writer killed), whole into ``dst``; returns the count.

    Every message the stream reader recovers from ``src`` is written, in file order, to a new
    bag with a full summary, index and metadata.yaml; topics, types, QoS and custom data
    are kept where ``src`` still has them. A recovery that fails part way (an unreadable
    source, a full disk, Ctrl-C) leaves no ``dst`` behind: no half bag.
    """
    check_apart([('recovery output', dst)], [('bag', src)])
    reader = BagReader(src)
    meta = reader.metadata
    n = 0
    out = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', BagRecoveryWarning)
            out = BagWriter(dst, overwrite=overwrite, custom_data=meta.get('custom_data'))
            for entry in meta['topics_with_message_count']:
                tm = entry['topic_metadata']
                out.add_topic(tm['name'], tm['type'], tm.get('offered_qos_profiles') or
                              'reliable')
            for msg in reader.messages():
                out.write(msg.topic, msg.log_time_ns, msg.data)
                n += 1
            if n == 0:  # a 0-byte or header-only file: nothing recovered is no success
                raise ValueError(f'recover_bag: {src} holds no message to recover (an empty '
                                 'or 0-byte file); nothing was written')
            out.close()
    except BaseException:
        if out is not None:  # what the writer made goes (an empty dst that was there stays)
            out.discard()
        raise
    return n
