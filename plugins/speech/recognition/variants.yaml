# Everyday pronunciations the CMU dictionary in the pocketsphinx wheel lacks, in CMU phones
# (plugins/speech/recognition/vocab.py adds them beside the dictionary's own): "yeah" said
# "yeh", "exactly" and "explain" with the vowel of "egg".  A domain file's own
# `pronunciations:` replace both the dictionary's and these.
yeah: [Y EH]
exactly: [EH G Z AE K T L IY]
explain: [EH K S P L EY N]
