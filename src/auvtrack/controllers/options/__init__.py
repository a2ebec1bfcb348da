"""Controller options, each declared once.

A controller lists its options as :class:`Option` declarations in an :class:`Options`
collection: name, default, type (number, integer, flag, choice, 3-vector), unit, the
paper's symbol and equation, a one-line description, validity bounds, search bounds
for a tuner, and, for choices, the number the kernel sees. Everything else is derived
from that one declaration:

* the constructor: ``ProposedController(feedback_gain=8.0)`` is checked by
  :meth:`Options.resolve`, its signature by :meth:`Options.signature`;
* ``settings()`` (every option, resolved) and the numpydoc ``Parameters`` section;
* the ``[controller]`` TOML schema: :meth:`Options.model` is a pydantic model per
  controller kind, one member of the discriminated union on ``controller.kind``;
* the parameter vector the compiled kernel reads: :class:`Layout` lists its entries
  (options by name, derived quantities as :class:`Entry`) and gives each an offset;
* the options table of the documentation: :meth:`Options.markdown_table`.

The declaration itself (:class:`Option`, :class:`Options`, :class:`Layout`,
:class:`Entry`) lives in :mod:`auvtrack.options`, below the controllers and the
environment, which both declare with it; this package re-exports it and adds
:mod:`.docs` (the generated reference of docs/controllers.md) and :mod:`.shared`
(options many controllers share).

Validity bounds (``gt``, ``ge``, ``lt``, ``le``) are hard limits: a value outside is
refused with one line naming the option. They are finite for every number, so
nothing reaching the compiled arithmetic or an allocation is unbounded (e.g.
``n_neurons <= 10000``, widths and thresholds bounded away from 0). ``search`` is the
closed interval a tuner searches within, a subset of the validity bounds; options
without it (the plant's limits, the sample time) are not tuning knobs.
"""

from ...options import KINDS, Entry, Layout, Option, Options
from .docs import BEGIN_MARK, END_MARK, options_reference, update_reference
from .shared import (
    INITIAL_WEIGHTS,
    NOMINAL_INERTIA,
    SAMPLE_TIME,
    TAU_MAX,
    basis_options,
    check_basis,
)

__all__ = [
    "Option",
    "Options",
    "Entry",
    "Layout",
    "SAMPLE_TIME",
    "TAU_MAX",
    "NOMINAL_INERTIA",
    "INITIAL_WEIGHTS",
    "basis_options",
    "check_basis",
    "KINDS",
    "BEGIN_MARK",
    "END_MARK",
    "options_reference",
    "update_reference",
]
