"""Every rclpy internal the project uses, in one place, checked when this module is imported.

The lockstep loop (``spin.py``, the dynamics node's real-time loop) waits on its subscriptions
with one persistent rcl wait set and takes messages itself, as rclpy's own executors and
``wait_for_message`` do, because rebuilding the executor's wait set costs ~180 us per hop. That
needs what rclpy does not export:

- ``rclpy_implementation.WaitSet(n_subs, 0, 0, 0, 0, 0, context.handle)`` with
  ``clear_entities()``, ``add_subscription(handle)`` and ``wait(timeout_ns)``;
- ``Subscription.handle`` (a context manager) and its ``take_message(msg_type, raw)``, which
  returns ``(message, info)`` or ``None`` when nothing is queued; the subscription's
  ``msg_type``, ``raw`` and ``callback`` attributes;
- ``rclpy_implementation.RCLError``, what ``Publisher.publish`` raises when rmw refuses a sample
  (``soaring bag play`` retries on it).

They are what ``ros-jazzy-rclpy==RCLPY_VERSION`` (pinned in requirements.lock) provides. A
missing one raises PrivateApiError at import, naming it, instead of a node misbehaving later;
tests/soaring_common/test_private_apis.py checks the behaviour each use relies on and that the
pin and the installed version are still the ones checked, so that an upgrade breaks a test.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rclpy.context import Context
from rclpy.impl.implementation_singleton import rclpy_implementation as _impl
from rclpy.subscription import Subscription

RCLPY_DISTRIBUTION = 'ros-jazzy-rclpy'
RCLPY_VERSION = '7.1.6'
"""The rclpy release whose internals were checked (requirements.lock pins the same)."""


class PrivateApiError(ImportError):
    """An rclpy internal the project relies on is missing (rclpy was upgraded or replaced)."""


def _require(owner: Any, owner_name: str, names: Sequence[str]) -> None:
    missing = [name for name in names if not hasattr(owner, name)]
    if missing:
        raise PrivateApiError(
            f'rclpy has no {", ".join(f"{owner_name}.{n}" for n in missing)}; soaring_common '
            f'relies on it (checked with {RCLPY_DISTRIBUTION}=={RCLPY_VERSION}, see '
            'soaring_common/private_apis.py)')


_require(_impl, 'rclpy_implementation', ('WaitSet', 'RCLError', 'Subscription'))
_require(_impl.WaitSet, 'rclpy_implementation.WaitSet',
         ('clear_entities', 'add_subscription', 'wait'))
_require(_impl.Subscription, 'rclpy_implementation.Subscription',
         ('take_message', '__enter__', '__exit__'))
_require(Subscription, 'rclpy.subscription.Subscription', ('handle',))
_require(Context, 'rclpy.context.Context', ('handle',))

RCLError: type[Exception] = _impl.RCLError
"""What rclpy raises when an rcl call fails (e.g. a publish refused by a full history)."""


class SubscriptionWaitSet:
    """One rcl wait set on up to ``size`` subscriptions, kept for the life of a spin loop."""

    def __init__(self, context: Context, size: int) -> None:
        self._wait_set = _impl.WaitSet(size, 0, 0, 0, 0, 0, context.handle)

    def wait(self, subscriptions: Sequence[Subscription], timeout_ns: int) -> None:
        """Block until one of ``subscriptions`` has a message, or ``timeout_ns`` has passed."""
        self._wait_set.clear_entities()
        for sub in subscriptions:
            self._wait_set.add_subscription(sub.handle)
        self._wait_set.wait(timeout_ns)


def take(sub: Subscription) -> Any | None:
    """The next message queued on ``sub`` (bytes for a raw subscription), or None."""
    with sub.handle:
        taken = sub.handle.take_message(sub.msg_type, sub.raw)
    return None if taken is None else taken[0]
