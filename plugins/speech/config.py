"""The speech plugin's config schema (JSON Schema, checked by the engine) and its defaults:
:data:`DEFAULTS` is the one place a default is written; the stages read theirs from it."""

from __future__ import annotations

from typing import Any

from .errors import SpeechError

_SECONDS = {"type": "number", "minimum": 0}

DEFAULTS: dict[str, dict[str, Any]] = {
    "wake": {"phrase": "hey rosa", "detector": "grammar", "threshold": 1e-30, "required": True,
             "listen": 6.0, "without": ["stop"], "loose": 2},
    "vad": {"engine": "silero", "aggressiveness": 2, "threshold": 0.5, "onset": 0.09,
            "pre_roll": 0.3, "hangover": 0.09, "silence": 0.5, "quick_silence": 0.09, "doubt": 0.25,
            "go_on": 0.5, "go_on_max": 0.21, "pause": 0.33, "pause_max": 0.12, "max_length": 10.0,
            "min_voiced": 0.12, "complete_confidence": 0.7, "above_floor": 12.0, "floor_over": 6.0,
            "floor_hold": 0.2, "babble_share": 0.9},
    "stt": {"engine": "pocketsphinx", "model": "domain", "partial_every": 0.3, "dither": 100.0,
            "denoise": 2.5, "nbest": 20, "decoder": {}, "adapted": {"fwdflatwbeam": 1e-40, "pip": 0.1},
            "model_dir": None, "beam": 5, "threads": 0},
    "nlu": {"min_confidence": 0.45},
    "adapt": {"online": True, "every": 5, "min_confidence": 0.0},
    "tts": {"enabled": True, "voice": "en-us", "rate": 175, "pitch": 50, "word_gap": 0,
            "tail": 0.3, "output": "device"},
}

SCHEMA: dict[str, Any] = {
    "type": "object", "additionalProperties": False,
    "properties": {
        "source": {"enum": ["microphone", "wav"], "default": "wav",
                   "description": "microphone: listen live; wav: only audio injected on the "
                                  "audio_file topic (scenarios, tests)"},
        "device": {"type": ["string", "integer"], "description": "input device name or index"},
        "wav_dir": {"type": "string", "minLength": 1,
                    "description": "folder that relative audio_file paths start at; default: the "
                                   "workstation file's folder"},
        "domain": {"type": "string", "minLength": 1,
                   "description": "speech domain file; default: the shipped cubes domain"},
        "nlu_model": {"type": "string", "minLength": 1,
                      "description": "trained NLU (.nlu.npz); default: beside the domain file"},
        "letters": {"anyOf": [{"const": "auto"},
                              {"type": "array", "items": {"type": "string", "pattern": "^[A-Z]$"},
                               "minItems": 1}],
                    "description": "letters the recogniser listens for; auto: those of the "
                                   "cubes in the scene, else A-Z"},
        "cache": {"type": "string", "description": "folder for the generated dictionary, "
                                                   "grammar and language model"},
        "voices": {"type": "string", "minLength": 1,
                   "description": "folder of each user's voice adaptation (rosa-engine speech "
                                  "enrol); default: $XDG_DATA_HOME/rosa/voices"},
        "wake": {"type": "object", "additionalProperties": False, "properties": {
            "phrase": {"type": "string", "minLength": 1},
            "detector": {"enum": ["grammar", "keyphrase"]},
            "threshold": {"type": "number", "exclusiveMinimum": 0},
            "required": {"type": "boolean",
                         "description": "false: every utterance is a command, no wake word"},
            "listen": _SECONDS,
            "loose": {"oneOf": [{"const": False}, {"type": "integer", "minimum": 0, "maximum": 3}],
                      "description": "the grammar detector also hears the phrase when its last "
                                     "word is among a transcript's first loose + 1 words "
                                     "(false: only at its start; the keyphrase detector has "
                                     "its own)"},
            "without": {"type": "array", "items": {"type": "string", "minLength": 1},
                        "uniqueItems": True,
                        "description": "intents heard from anyone without the wake word "
                                       "(default: stop, since anyone may stop the robot)"}}},
        "vad": {"type": "object", "additionalProperties": False, "properties": {
            "engine": {"enum": ["silero", "webrtc"],
                       "description": "silero (default, better in noise) or webrtc (the paper's)"},
            "aggressiveness": {"type": "integer", "minimum": 0, "maximum": 3},
            "threshold": {"type": "number", "minimum": 0, "maximum": 1},
            **{k: _SECONDS for k in ("onset", "pre_roll", "hangover", "silence", "quick_silence",
                                     "go_on_max", "pause_max", "max_length", "min_voiced",
                                     "floor_hold")},
            "above_floor": {"type": "number", "minimum": 0,
                            "description": "dB the voice must stand above the room's background "
                                           "(talk behind the user) to keep a segment open; 0: off"},
            "floor_over": {"type": "number", "exclusiveMinimum": 0,
                           "description": "seconds the background's level is learnt over"},
            "babble_share": {"type": "number", "minimum": 0, "maximum": 1,
                             "description": "share of those seconds the VAD must hear as speech "
                                            "for the voice to have to stand out of the room"},
            "doubt": {"type": "number", "minimum": 0,
                      "description": "pause that ends words likely but not surely a whole command "
                                     "(the understanding unsure, or a next best guess whole); at "
                                     "least quick_silence, less than the silence"},
            "complete_confidence": {"type": "number", "minimum": 0, "maximum": 1,
                                    "description": "the understanding's least probability for "
                                                   "words to end a command early"},
            "pause": {"type": "number", "minimum": 0,
                      "description": "pause that ends any other whole command, in words of the "
                                     "speaker's pace; at most pause_max seconds, at least "
                                     "quick_silence"},
            "go_on": {"type": "number", "minimum": 0,
                      "description": "pause that ends a pick or take that may go on (\"and put "
                                     "it on the B\"), in words of the speaker's pace; at most "
                                     "go_on_max seconds, at least the hangover"}}},
        "stt": {"type": "object", "additionalProperties": False, "properties": {
            "engine": {"enum": ["pocketsphinx", "whisper"],
                       "description": "pocketsphinx (default, bundled) or whisper (optional: the "
                                      "whisper extra and a model folder, stt.model_dir)"},
            "model_dir": {"type": "string", "minLength": 1,
                          "description": "whisper: the folder of a CTranslate2 Whisper model "
                                         "(model.bin, config.json, tokenizer.json)"},
            "beam": {"type": "integer", "minimum": 1, "description": "whisper: beam size"},
            "threads": {"type": "integer", "minimum": 0,
                        "description": "whisper: CPU threads, 0 for CTranslate2's own choice"},
            "model": {"enum": ["domain", "grammar", "general"],
                      "description": "pocketsphinx's language model"},
            "partial_every": _SECONDS, "dither": _SECONDS,
            "nbest": {"type": "integer", "minimum": 0,
                      "description": "next best guesses the NLU may pick a whole command from"},
            "denoise": {"type": "number", "minimum": 0,
                        "description": "noise suppression strength, 0 for none"},
            "decoder": {"type": "object", "additionalProperties": {"type": ["number", "string", "boolean"]},
                        "description": "pocketsphinx options on top of the recogniser's own, "
                                       "e.g. {fwdflatlw: 9, wip: 0.2}"},
            "adapted": {"type": "object", "additionalProperties": {"type": ["number", "string", "boolean"]},
                        "description": "pocketsphinx options of the domain search with a person's "
                                       "adapted voice, unless decoder sets them: a wider word "
                                       "beam (fwdflatwbeam) and a phone insertion penalty (pip)"}}},
        "nlu": {"type": "object", "additionalProperties": False, "properties": {
            "min_confidence": {"type": "number", "minimum": 0, "maximum": 1}}},
        "adapt": {"type": "object", "additionalProperties": False, "properties": {
            "online": {"type": "boolean",
                       "description": "learn the signed-in person's voice further from the "
                                      "commands understood"},
            "every": {"type": "integer", "minimum": 1,
                      "description": "commands between two updates of their voice"},
            "min_confidence": {"type": "number", "minimum": 0, "maximum": 1,
                               "description": "only commands understood at least this surely"}}},
        "tts": {"type": "object", "additionalProperties": False, "properties": {
            "enabled": {"type": "boolean"},
            "voice": {"type": "string", "minLength": 1},
            "rate": {"type": "number", "minimum": 80, "maximum": 450},
            "pitch": {"type": "number", "minimum": 0, "maximum": 99},
            "word_gap": {"type": "integer", "minimum": 0},
            "tail": _SECONDS,
            "output": {"type": "string", "minLength": 1,
                       "description": "device, none, or a folder to write each utterance to"}}},
    },
}


def merged(config: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Each section's defaults with the workstation's settings on top."""
    return {k: {**v, **(config.get(k) or {})} for k, v in DEFAULTS.items()}


def check(c: dict[str, dict[str, Any]]) -> None:
    """What the schema cannot say of the merged config ``c``; a SpeechError names the key."""
    vad = c["vad"]
    for key, least in (("go_on_max", "hangover"), ("pause_max", "quick_silence"),
                       ("doubt", "quick_silence")):
        if not vad[least] <= vad[key] < vad["silence"]:
            raise SpeechError(f"config.vad.{key} is {vad[key]} s; it must be at least the "
                              f"{least.replace('_', ' ')} ({vad[least]} s) and less than the "
                              f"silence ({vad['silence']} s)")
