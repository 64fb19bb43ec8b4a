"""Speaker adaptation: the recogniser's model moved towards one person's voice (:mod:`.adapt`),
and where each person's adapted model is kept as personal data (:mod:`.voices`)."""
