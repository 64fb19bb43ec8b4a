# Fitted by benchmarks/speech_calibrate.py on 595 dev commands of the speech
# benchmark run at git 59d0ec5 (2026-12-25); refit after a change to
# the recogniser or the understanding (plugins/speech/nlu/confidence.py).
weights:
  understanding: 0.2197
  recogniser: 3.8842
  templates: 0.4761
  words: -1.9848
  bias: -3.3645
