"""Shared pytest fixtures."""

from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]

pytest_plugins = ["pytester"]


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    """The shared read-only data folder ``../shared`` next to the repository.

    Unlicensed reference data (``profiles/found``) live only there and are used only by tests. Tests
    using this fixture are skipped when the folder is absent (e.g. on a fresh clone).
    """
    d = (REPO_ROOT / ".." / "shared").resolve()
    if not d.is_dir():
        pytest.skip(f"shared reference data folder {d} not present (it is not part of the repository)")
    return d


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """In CI (``CI=true``), where ``../shared`` and every dependency are present, a skipped test is a
    failure: a skip there hides a missing install step or missing reference data. Locally a test may
    skip, saying why."""
    import os

    outcome = yield
    rep = outcome.get_result()
    if os.environ.get("CI", "").lower() == "true" and rep.skipped and not hasattr(rep, "wasxfail"):
        reason = rep.longrepr[2] if isinstance(rep.longrepr, tuple) else str(rep.longrepr)
        rep.outcome = "failed"
        rep.longrepr = f"skipped in CI, which has every dependency and ../shared: {reason}"


@pytest.fixture(scope="session", autouse=True)
def _table_cache_per_session(tmp_path_factory):
    """The on-disk table cache of one test session lives in its temporary directory: tests share it with
    each other (the first build of a route's tables serves the rest) but never read entries a previous
    session or the user's own runs left in ``~/.cache``."""
    import os

    old = os.environ.get("TURNOUT_WEAR_CACHE")
    os.environ["TURNOUT_WEAR_CACHE"] = str(tmp_path_factory.mktemp("table-cache"))
    yield
    if old is None:
        os.environ.pop("TURNOUT_WEAR_CACHE", None)
    else:
        os.environ["TURNOUT_WEAR_CACHE"] = old
