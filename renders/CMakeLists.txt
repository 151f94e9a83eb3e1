# Filled in by the renders/ work.
