"""A campaign's draws as a Gymnasium environment's domain randomisation.

:func:`training_domain` turns a campaign config (its run tables and ``[uncertainty]``)
into the ``domain`` of :class:`~auvtrack.envs.TrackingEnv` and
:class:`~auvtrack.envs.TrackingVectorEnv`: the episode of sample index i gets the plant
and start of the campaign's sample i, built exactly as the campaign builds its cases
(:func:`~auvtrack.campaign.runner.build_cases`, then the drawn plant swapped in by
:func:`~auvtrack.campaign.runner.case_scenario`), from the :data:`~.draws.TRAINING`
stream by default. A policy so trains on the campaign's distribution of vehicles, currents
and starts while the samples a campaign evaluates it on (the :data:`~.draws.EVALUATION`
stream) stay held out.

A draw is a plant, its water and a start; what the policy observes is the environment's
own choice: its ``measurement`` and ``loop_profile`` options (the true state by default,
the measured pose and velocity with ``loop_profile="realistic"``), its ``noise`` and its
``control_period``. The campaign config's ``[sensor_noise]``, ``[measurement]`` and
controller sample time, and a drawn ``noise_scale``, are not passed on: give the
environment the loop the policy is to be evaluated on (``examples/train_ppo.py
--loop-profile``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..config import read_toml
from ..envs._domain import EpisodeDraw
from .draws import TRAINING
from .runner import build_cases, case_scenario
from .spec import CampaignSpec, parse_campaign

__all__ = ["training_domain"]


def training_domain(
    campaign: CampaignSpec | dict | str | Path, *, stream: int = TRAINING
) -> Callable[[int], EpisodeDraw]:
    """``domain(index) -> EpisodeDraw``: the plant and start of the campaign's sample ``index``.

    Parameters
    ----------
    campaign : CampaignSpec, dict or path
        A parsed campaign, a campaign config as read from TOML, or the path of its file
        (``examples/campaign.toml``).
    stream : int
        The draws' stream: :data:`~auvtrack.campaign.draws.TRAINING` (default) or
        :data:`~auvtrack.campaign.draws.EVALUATION` (the campaign's own samples: only to
        compare a policy on them, never to train on them).
    """
    if isinstance(campaign, (str, Path)):
        campaign = read_toml(campaign)
    spec = campaign if isinstance(campaign, CampaignSpec) else parse_campaign(campaign)
    label = next(iter(spec.controllers))

    def domain(index: int) -> EpisodeDraw:
        case = build_cases(spec, indices=[index], stream=stream, controllers=[label])[0]
        scenario = case_scenario(case.payload)[0]  # (scenario, t0, settling band)
        return EpisodeDraw(
            vehicle=scenario.vehicle,
            current=scenario.current,
            environment=scenario.environment,
            initial_position=scenario.initial_position,
            initial_velocity=scenario.initial_velocity,
        )

    return domain
