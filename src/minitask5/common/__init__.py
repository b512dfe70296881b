"""Shared helpers every layer may use, and that use nothing of the package: geometry (the one ``Pose`` and
``wrap_angle``), grid geometry and the grid graph, node parameters, atomic files, subscription watching."""
