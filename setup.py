"""Build of the optional compiled hot path (issue 11, speed): ``wholebody/sim/_mujoco_readout.pyx``
(the MuJoCo readout's contact sums and ankle wrench), ``wholebody/body/_joint_limits.pyx`` (the
IK's joint-limit tests), ``wholebody/control/_inner_loop_kernels.pyx`` (the inner ZMP loop's
momentum observer and commanded-CoM integration) and ``wholebody/gait/_support_margin.pyx`` (the
signed margin's inside test).

Everything else is in pyproject.toml. The extension is optional: where it cannot be built (no C
compiler), the install goes on and the MuJoCo backend, the IK, the inner loop and the signed margin run their Python code (the same numbers).
``-ffp-contract=off``: no fused multiply-add, so the compiled sums round like Python's floats.
In a source tree used without installing (``WHOLEBODY_SRC``): ``python setup.py build_ext --inplace``.
"""

from setuptools import Extension, setup

try:
    from Cython.Build import cythonize
except ImportError:  # pragma: no cover - Cython is a build requirement (pyproject.toml)
    cythonize = None

extensions = []
if cythonize is not None:
    extensions = cythonize(
        [Extension(name, [path], extra_compile_args=["-O2", "-ffp-contract=off"], optional=True)
         for name, path in (("wholebody.sim._mujoco_readout", "wholebody/sim/_mujoco_readout.pyx"),
                            ("wholebody.body._joint_limits", "wholebody/body/_joint_limits.pyx"),
                            ("wholebody.control._inner_loop_kernels", "wholebody/control/_inner_loop_kernels.pyx"),
                            ("wholebody.gait._support_margin", "wholebody/gait/_support_margin.pyx"))],
        compiler_directives={"language_level": "3"},
    )

setup(ext_modules=extensions)
