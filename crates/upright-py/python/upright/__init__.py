"""upright: predict human movement by optimal control, from Python.

    import upright
    model = upright.Model("models/sts_amputee_left.osim")
    study = upright.Study.from_file("studies/sts_amputee_left.toml")
    study.set("prosthesis.stiffness", 600)
    result = study.predict(intervals=25)
    result.series["knee_angle_r_deg"]

Every error is an ``upright.Error`` (``ModelError``, ``StudyError``, ``SolveError``)
carrying upright's message with file and line.
"""

from ._upright import Error, Model, ModelError, Result, SolveError, Study, StudyError, equilibrium, ik, ioc, sweep

__all__ = ["Error", "Model", "ModelError", "Result", "SolveError", "Study", "StudyError", "equilibrium", "ik", "ioc", "sweep"]
