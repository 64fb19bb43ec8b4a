"""Understanding: intents and CubeAction entities from a transcript, trained on the domain file."""
