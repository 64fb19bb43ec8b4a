"""Understanding: intents and CubeAction entities from a transcript (:mod:`.understand`),
trained on sentences generated from the domain file (:mod:`.train`, :mod:`.features`,
:mod:`.softmax`); how sure the plugin is of an intent (:mod:`.confidence`), and which commands
name no cube on the table and are refused (:mod:`.refuse`)."""
