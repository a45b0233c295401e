"""scm: the DLR Soil Contact Model (terramechanics) engine, from Python.

    import scm
    summary = scm.run_scene("datasets/scenes/wheel-sinkage-dry-sand.json", "out/sinkage")
    print(summary["sinkage"], summary["timing"]["real_time_factor"])

run_scene runs a scene file exactly as `scm run SCENE --out DIR` does (the same files, the same
numbers) and returns its summary.json as a dict. Bad input raises scm.InputError (a ValueError
whose message names the file, the field and the value); a failure mid-run raises scm.RunError.
"""
from ._scm import InputError, RunError, Simulation, run_scene

__all__ = ["InputError", "RunError", "Simulation", "run_scene"]
