"""Rewriting a damaged bag whole: :func:`recover_bag`."""

from __future__ import annotations

from pathlib import Path
import shutil
import warnings


from damper_control.bag.format import BagRecoveryWarning
from damper_control.bag.reader import BagReader
from damper_control.bag.writer import BagWriter


def recover_bag(src, dst, *, overwrite=False) -> int:
    """Rewrite a bag, finalized or not (writer killed), whole into ``dst``; returns the count.

    Every message the stream reader recovers from ``src`` is written, in file order, to a new
    bag with a full summary, index and metadata.yaml; topics, types, QoS and custom data
    are kept where ``src`` still has them. A recovery that fails part way (an unreadable
    source, a full disk, Ctrl-C) leaves no ``dst`` behind: no half bag.
    """
    reader = BagReader(src)
    meta = reader.metadata
    if Path(dst).resolve() == reader.path.resolve():
        raise ValueError('recover_bag: the destination must differ from the source')
    n = 0
    existed = Path(dst).exists()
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
            out.close()
    except BaseException:
        if out is not None:
            out.close()
            if not existed:  # ours alone: remove it whole
                shutil.rmtree(dst, ignore_errors=True)
        raise
    return n
