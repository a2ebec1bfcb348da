"""Tuning a controller's gains, one concept a module (the parts of :mod:`..tune`):

- :mod:`.settings`: ``[tune]`` and the cost of a trial;
- :mod:`.space`: the search space, from the controller's declared option bounds;
- :mod:`.trial`: one trial's training cases on the engine, its rows and cost;
- :mod:`.optimiser`: the Optuna study (storage, sampler, resume, several processes);
- :mod:`.files` and :mod:`.figures`: what a study writes;
- :mod:`.evaluation`: every controller tuned equally, then evaluated held out.
"""
