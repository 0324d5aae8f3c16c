"""Output: fields and mode shapes for ParaView, result tables."""
