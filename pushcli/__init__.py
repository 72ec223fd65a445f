"""pushcli: effect-aware robot pushing after Ruiz-Ugalde, Cheng and Beetz, "Fast Adaptation for
Effect-aware Pushing" (IEEE-RAS Humanoids 2011)."""

__version__ = "0.1.0"
