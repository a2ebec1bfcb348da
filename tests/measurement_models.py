"""Measurement models shared by the tests of the environments (not a test module)."""

from auvtrack.measurement import ChannelGroup, Measurement

MIXED = Measurement(
    pose=ChannelGroup(
        rate=7.0,
        delay=0.15,
        noise_std=[0.1, 0.1, 0.01],
        dropout_probability=0.3,
        outages=[(1.0, 1.6)],
    ),
    velocity=ChannelGroup(
        rate=13.0, noise_std=[0.01, 0.01, 0.002], correlation_time=0.3, dropout_probability=0.1
    ),
)
"""Every part of the model at once: rates whose samples fall inside a 20 Hz control period
(7 Hz and 13 Hz), a delay, white and Gauss-Markov noise, dropouts and an outage (its hold
makes the ring of recent states longer than the delay's)."""
