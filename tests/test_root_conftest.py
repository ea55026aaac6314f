"""The repository's own ``conftest.py``: a chapter whose kernel died before it answered
(before any cell ran) is started once more, and nothing else is run again."""

import importlib.util
import inspect
from pathlib import Path

import pytest
from jupyter_client.client import KernelClient

ROOT = Path(__file__).resolve().parents[1]


def _root_conftest():
    spec = importlib.util.spec_from_file_location("root_conftest", ROOT / "conftest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


ROOT_CONFTEST = _root_conftest()


class NotebookItem:  # named as nbmake's item is: the hook tells the chapters by it
    nodeid = ".nbmake/book/06_min_pitch.ipynb::06_min_pitch.ipynb"

    def __init__(self, second=None):
        self.calls, self.second = 0, second

    def runtest(self):
        self.calls += 1
        if self.second is not None:
            raise self.second


class OtherItem(NotebookItem):
    pass


def _call(item, error):
    """Drive the hook as pluggy does: the test's own call raised ``error``."""
    hook = ROOT_CONFTEST.pytest_runtest_call(item)
    next(hook)
    try:
        hook.throw(error)
    except StopIteration as done:
        return done.value
    raise AssertionError("the hook did not finish")


def test_a_chapter_whose_kernel_died_before_answering_is_started_once_more(capsys):
    item = NotebookItem()
    _call(item, RuntimeError(ROOT_CONFTEST.KERNEL_DIED))
    assert item.calls == 1
    assert "started once more" in capsys.readouterr().err


def test_a_second_death_fails_the_chapter():
    item = NotebookItem(second=RuntimeError(ROOT_CONFTEST.KERNEL_DIED))
    with pytest.raises(RuntimeError, match=ROOT_CONFTEST.KERNEL_DIED):
        _call(item, RuntimeError(ROOT_CONFTEST.KERNEL_DIED))
    assert item.calls == 1  # once more, not again and again


@pytest.mark.parametrize(
    "item, error",
    [
        (NotebookItem(), RuntimeError("a cell failed")),  # a real failure of the chapter
        (NotebookItem(), AssertionError(ROOT_CONFTEST.KERNEL_DIED)),
        (OtherItem(), RuntimeError(ROOT_CONFTEST.KERNEL_DIED)),  # not a chapter
    ],
)
def test_nothing_else_is_run_again(item, error):
    with pytest.raises(type(error)):
        _call(item, error)
    assert item.calls == 0


def test_jupyter_client_says_so_when_the_kernel_dies_before_answering():
    """The message the hook looks for is jupyter_client's own, and nbmake's item is named
    as the hook expects: an upgrade that changes either fails here, not silently."""
    from nbmake.pytest_items import NotebookItem as Chapter

    source = inspect.getsource(KernelClient._async_wait_for_ready)
    assert f'"{ROOT_CONFTEST.KERNEL_DIED}"' in source
    assert Chapter.__name__ == NotebookItem.__name__
