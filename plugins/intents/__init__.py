"""The intent vocabulary of a workstation fed by scripted or typed intents (no speech)."""
