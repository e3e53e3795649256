"""The measurement chain (thesis chapter 7): what is measured (:mod:`.channels`, the one
documented measurement vector) and how each sensor distorts it (:mod:`.models`)."""
