"""Push campaigns: many scenarios from one campaign file, run on a process pool or a
Dask cluster, stored one row per case in a resumable Parquet dataset, summarised as
survival maps.

Modules (one concept each):

* :mod:`.spec`      -- the campaign file (``base:`` scenario, ``grid:``, ``samples:``, ``seed:``).
* :mod:`.case`      -- expansion of a spec into concrete validated scenarios with stable ids.
* :mod:`.store`     -- ``DIR/results.parquet``: append-only Parquet dataset, one row per case.
* :mod:`.executor`  -- local process pool or ``dask.distributed`` client; resume; error rows.
* :mod:`.summaries` -- survival maps, admissible energy vs gamma_certified, Markdown table.
"""

from __future__ import annotations

from .case import Case, case_id, expand
from .spec import CampaignSpec, GridAxis, load_campaign, parse_campaign

__all__ = ["CampaignSpec", "GridAxis", "Case", "case_id", "expand", "load_campaign", "parse_campaign"]
