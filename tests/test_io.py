"""railhunt.io: the cross-process lock that guards a cache entry."""

import threading

from railhunt.io import exclusive


def test_a_second_holder_waits_until_the_first_releases(tmp_path):
    lock = tmp_path / "entry.lock"
    order, held, release = [], threading.Event(), threading.Event()

    def first():
        with exclusive(lock):
            order.append("first in")
            held.set()
            release.wait(10)
            order.append("first out")

    def second():
        held.wait(10)
        with exclusive(lock):  # a separate open file description: flock makes it wait for the first
            order.append("second in")

    a, b = threading.Thread(target=first), threading.Thread(target=second)
    a.start()
    b.start()
    b.join(0.3)
    assert order == ["first in"]  # the second is still waiting
    release.set()
    a.join(10)
    b.join(10)
    assert order == ["first in", "first out", "second in"]


def test_the_lock_is_released_when_the_block_raises(tmp_path):
    lock = tmp_path / "sub" / "entry.lock"
    try:
        with exclusive(lock):
            raise ValueError("inside")
    except ValueError:
        pass
    done = []

    def again():
        with exclusive(lock):
            done.append(True)

    t = threading.Thread(target=again)
    t.start()
    t.join(5)
    assert done == [True]
