"""Operators, one module per feature: poll, read via ``scene``, compute via ``geometry``,
write via ``scene``, report."""
