"""The self-contained report of every analysis for a case (``thermovib report``)."""
