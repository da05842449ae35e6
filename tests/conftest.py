"""Shared test settings."""

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

from tests._extras import example_urdf

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")

settings.register_profile(
    "ftdesign",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
settings.load_profile("ftdesign")


@pytest.fixture(scope="session")
def panda_urdf() -> str:
    """Path of example-robot-data's Panda URDF (its tool frame is ``panda_hand_tcp``).

    Skips the test, naming what to install, when example-robot-data or pinocchio is
    missing; the lookup happens when a test asks for it, not at import.
    """
    return example_urdf("panda")
