import pytest

from auvtrack.controllers import CONTROLLERS
from auvtrack.controllers.checker import check_controller


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_every_registered_controller_passes_the_checker(name):
    check_controller(CONTROLLERS[name]())


def test_checker_catches_a_broken_controller():
    from auvtrack.controllers import ProposedController

    class Broken(ProposedController):
        name = "broken"

        def settings(self):
            return {}

    with pytest.raises(AssertionError, match="settings"):
        check_controller(Broken())
