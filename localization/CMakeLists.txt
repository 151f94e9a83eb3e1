# Filled in by the localization/ work.
