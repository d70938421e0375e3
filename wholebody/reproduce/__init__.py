"""Reproduction of the paper's Section IV on the LIPM (Figs. 2-6, Tables II-III).

:mod:`.reproduction` runs the experiments; :mod:`.figures` draws them (matplotlib, loaded late).
"""

from .reproduction import (AxisRun, Reproduction, random_force, reproduce, run_axis, summary_dict,
                           table_disturbances, write_outputs)

__all__ = ["AxisRun", "Reproduction", "random_force", "reproduce", "run_axis", "summary_dict",
           "table_disturbances", "write_outputs"]
