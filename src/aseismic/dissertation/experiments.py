"""The seed's tables for ``aseismic experiment``, registered with the laboratory
(:func:`~aseismic.lab.tabulation.register_tables`) when this module is imported: an experiment on a
bracing rig reports Table 4.1's layout, on a tendon rig Tables 5.2, 5.3 and 5.5, on a mass-driver
rig Tables 6.2 and 6.3. Table 4.1 comes from a laboratory's records as well (no rig); the others
compute on the rig itself (its poles, the disconnected-sensor tests, its table's bandwidth)."""

from aseismic.dissertation.chapter_4 import table_4_1
from aseismic.dissertation.chapter_5 import tables as tendon_tables
from aseismic.dissertation.chapter_6 import tables as mass_driver_tables
from aseismic.lab.tabulation import register_tables

register_tables("bracing", table_4_1.experiment_tables)
register_tables("tendons", tendon_tables.experiment_tables, needs_rig=True)
register_tables("mass-driver", mass_driver_tables.experiment_tables, needs_rig=True)
