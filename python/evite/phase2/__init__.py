"""Phase 2 (the paper's §3.2–3.3; docs/model.md): from a phase-1 run to the runs of the controllers.

``discretise``: the k-means discretisation of a phase-1 archive, cached beside it. ``priors``: the trajectories
EvITE's tables are filled from. ``explore``: one run of a method's controller in an arena, and the table files of
the EvITE controller. The paper's experiment (``evite.experiment``) runs them for every arena, method and run.

This face imports none of its modules: the methods (``evite.methods``) read the discretisation and the priors,
and ``explore`` starts the methods' controllers.
"""
