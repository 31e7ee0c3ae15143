"""core.fileio: the one atomic write, against what open() does and what a failure must leave.

Truth: the mode a plain ``open(path, 'w')`` gives a new file under the same umask (the test
makes such a file beside the atomic one), the bytes read back, and the directory listing
(no temporary file may remain, whatever went wrong).
"""

import os
import stat

import pytest

from damper_control.core import fileio


@pytest.fixture
def umask():
    """Set the process umask for one test; the old one is put back afterwards."""
    old = os.umask(0o022)
    os.umask(old)
    yield os.umask
    os.umask(old)


def _mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.mark.parametrize('mask, want', [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_the_mode_a_plain_open_gives(tmp_path, umask, mask, want):
    umask(mask)
    fileio.atomic_write_text(tmp_path / 'atomic.yaml', 'a: 1\n')
    with open(tmp_path / 'plain.yaml', 'w', encoding='utf-8') as fh:
        fh.write('a: 1\n')
    assert _mode(tmp_path / 'atomic.yaml') == _mode(tmp_path / 'plain.yaml') == want
    assert fileio.new_file_mode() == want


def test_reading_the_umask_does_not_change_it(umask):
    umask(0o027)
    assert fileio.current_umask() == 0o027
    assert os.umask(0o027) == 0o027  # still what the test set


def test_the_text_is_written_whole_as_utf8_and_nothing_else_is_left(tmp_path):
    text = 'curve: ours\n\u00e9t\u00e9: 30 \u00b0C\n' * 1000
    target = tmp_path / 'curve.yaml'
    fileio.atomic_write_text(target, text)
    assert target.read_bytes() == text.encode('utf-8')
    assert os.listdir(tmp_path) == ['curve.yaml']


def test_newline_empty_keeps_crlf_and_none_translates(tmp_path):
    fileio.atomic_write_text(tmp_path / 'a.csv', 'x,y\r\n1,2\r\n', newline='')
    assert (tmp_path / 'a.csv').read_bytes() == b'x,y\r\n1,2\r\n'
    fileio.atomic_write_text(tmp_path / 'b.txt', 'x\ny\n')
    assert (tmp_path / 'b.txt').read_bytes() == 'x\ny\n'.replace('\n', os.linesep).encode()


def test_replacing_a_file_swaps_it_whole(tmp_path):
    target = tmp_path / 'metadata.yaml'
    target.write_text('old\n', encoding='utf-8')
    inode = os.stat(target).st_ino
    fileio.atomic_write_text(str(target), 'new\n')  # str paths too
    assert target.read_text(encoding='utf-8') == 'new\n'
    # A rename, not a rewrite in place: a reader holding the old file keeps the old bytes.
    assert os.stat(target).st_ino != inode
    assert os.listdir(tmp_path) == ['metadata.yaml']


def test_a_text_that_cannot_be_encoded_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / 'curve.yaml'
    target.write_text('old: 1\n', encoding='utf-8')
    with pytest.raises(UnicodeEncodeError):
        fileio.atomic_write_text(target, 'new: 1\n' * 10000 + '\ud800')  # a lone surrogate
    assert target.read_text(encoding='utf-8') == 'old: 1\n'
    assert os.listdir(tmp_path) == ['curve.yaml']


def test_a_failing_fsync_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    # A full disk or an I/O error surfaces at fsync: nothing may be renamed over the target.
    target = tmp_path / 'history.csv'
    target.write_text('old\n', encoding='utf-8')

    def broken(fd):
        raise OSError(28, 'No space left on device')
    monkeypatch.setattr(fileio.os, 'fsync', broken)
    with pytest.raises(OSError, match='No space'):
        fileio.atomic_write_text(target, 'new\n')
    monkeypatch.undo()
    assert target.read_text(encoding='utf-8') == 'old\n'
    assert os.listdir(tmp_path) == ['history.csv']


def test_an_interrupt_during_the_write_leaves_no_temporary(tmp_path, monkeypatch):
    # Ctrl-C is a BaseException, not an Exception: the clean-up must still run.
    def interrupted(src, dst):
        raise KeyboardInterrupt
    monkeypatch.setattr(fileio.os, 'replace', interrupted)
    with pytest.raises(KeyboardInterrupt):
        fileio.atomic_write_text(tmp_path / 'a.yaml', 'x\n')
    monkeypatch.undo()
    assert os.listdir(tmp_path) == []


def test_a_missing_directory_is_an_error_and_creates_nothing(tmp_path):
    with pytest.raises(FileNotFoundError):
        fileio.atomic_write_text(tmp_path / 'nope' / 'a.yaml', 'x\n')
    assert os.listdir(tmp_path) == []


def test_a_non_text_argument_is_refused_without_a_trace(tmp_path):
    with pytest.raises(TypeError):
        fileio.atomic_write_text(tmp_path / 'a.yaml', b'bytes are not text')
    assert os.listdir(tmp_path) == []


def test_overlap_is_contains_lies_inside_or_apart(tmp_path):
    from damper_control.core.fileio import overlap
    (tmp_path / 'a' / 'b').mkdir(parents=True)
    (tmp_path / 'a' / 'b' / 'f').write_text('x')
    os.symlink(tmp_path / 'a', tmp_path / 'link')
    os.link(tmp_path / 'a' / 'b' / 'f', tmp_path / 'hard')
    a = tmp_path / 'a'
    assert overlap(a, a) == 'is'
    assert overlap(str(a) + '/', a) == 'is'
    assert overlap(tmp_path / 'link', a / 'b') == 'contains'  # the link followed
    assert overlap(tmp_path / 'hard', a / 'b' / 'f') == 'is'  # the same file
    assert overlap(a, a / 'b' / 'f') == 'contains'
    assert overlap(a / 'b' / 'new' / 'x', a / 'b') == 'lies inside'  # need not exist
    assert overlap(tmp_path / 'ab', a) is None  # a name prefix is no parent
    assert overlap(a / 'c', a / 'b') is None
    assert overlap('/', a) == 'contains'


def test_check_apart_names_both_places_and_checks_the_outputs_against_each_other(tmp_path):
    from damper_control.core.fileio import check_apart, OverlapError
    check_apart([('--out', tmp_path / 'o'), ('--plot', None)], [('bag', tmp_path / 'b')])
    with pytest.raises(OverlapError, match=r'--out .*: is the input bag '):
        check_apart([('--out', tmp_path / 'b')], [('bag', tmp_path / 'b')])
    with pytest.raises(OverlapError, match=r'--plot .*: lies inside the output --out'):
        check_apart([('--out', tmp_path / 'o'), ('--plot', tmp_path / 'o' / 'f')], [])
    with pytest.raises(KeyError):
        check_apart([('--out', tmp_path)], [('x', tmp_path / 'x')], error=KeyError)
