# The speech domain of WS1 (paper 5.7.4): what a user may say to the cube robot.
#
# This one file generates the NLU training sentences, the speech recogniser's JSGF grammar
# and n-gram language model, and its pronouncing dictionary, so the recogniser's vocabulary
# can never drift from what is understood.  Rebuild the NLU model after editing it:
#     rosa-engine speech train
#
# Template syntax (JSGF-like):
#   word word        a sequence          (a | b c)   alternatives
#   [optional]       may be left out     <rule>      a rule from `rules`
#   <role:rule>      a rule whose slots belong to the cube `role`: source, destination or
#                    relative (the cube a "next to" is about)
#   {slot}           a value of a slot from `slots`; its words are tagged with the slot
#
# Intents with an `operation` are cube commands: the entities are the paper's CubeAction
# form {source, destination} (5.3.3), each {letter, color, position}; `defaults` fill in what
# the sentence leaves implicit (picking puts the cube into the gripper, [0, 0, -1]).
domain: cubes
language: en-us

slots:
  letter: {letters: true}                # A-Z, spoken as letter names (see `letters`)
  color:
    values:
      black: [black, dark]
      white: [white, light]
  pointed_cube:                          # a cube the user points at: position "spot"
    position: spot
    phrases: [this one, that one, "this <cube>", "that <cube>", this, that, "this {color} <cube>",
              "that {color} <cube>", "this {color} one", "that {color} one",
              the one i am pointing at, "the <cube> i am pointing at", the one here, "the <cube> here"]
  pointed_place:                         # a place the user points at: position "spot"
    position: spot
    phrases: [here, there, over here, over there, right here, right there, where i am pointing,
              where i point, "(on | onto | to | at | in) (this | that) (spot | position | place | field | square)"]
  held_cube:                             # the cube in the robot's gripper: [0, 0, -1]
    position: gripper
    phrases: [it, "the <cube> you are holding", "the <cube> in your hand",
              "the <cube> in your gripper", what you are holding, the one you are holding,
              "your <cube>", the one in your gripper]

# How letters are spoken.  The recogniser writes each letter as one capital; the NLU also
# reads these spellings in typed or injected text.
letters:
  A: [a, ay]
  B: [b, bee]
  C: [c, see, cee]
  D: [d, dee]
  E: [e]
  F: [f, ef]
  G: [g, gee]
  H: [h, aitch]
  I: [i, eye]
  J: [j, jay]
  K: [k, kay]
  L: [l, el]
  M: [m, em]
  N: [n, en]
  O: [o, oh]
  P: [p, pee]
  Q: [q, cue, queue]
  R: [r, are]
  S: [s, es]
  T: [t, tee]
  U: [u, you]
  V: [v, vee]
  W: [w]
  X: [x, ex]
  Y: [y, why]
  Z: [z, zee, zed]

# Pronunciations (CMU phones) for words the bundled dictionary lacks or says differently.
# Add the words of a new wake phrase here if `rosa-engine speech check` says they are missing.
pronunciations:
  rosa: [R OW Z AH]

rules:
  cube: [cube, block, square block, letter cube, box, brick, piece]
  polite: [please, could you, can you, would you, could you please, can you please,
           would you please, i want you to, i would like you to, now, okay, robot]
  thanks: [please, thanks, thank you, for me, now, right now]
  desc:                                  # a cube described by letter and/or colour
    - "the {color} <cube> {letter}"
    - "the {color} {letter}"
    - "the {letter}"
    - "the <cube> {letter}"
    - "the {letter} <cube>"
    - "the {color} {letter} <cube>"
    - "the <cube> with the letter {letter}"
    - "the {color} <cube> with the letter {letter}"
    - "the {color} <cube> with (a | an) {letter}"
    - "the <cube> with (a | an) {letter} on it"
    - "the {color} <cube> (that says | showing | marked) {letter}"
    - "(a | the | one) {color} <cube>"
    - "the {color} one"
    - "letter {letter}"
    - "{letter}"
  pointed: ["{pointed_cube}"]            # a cube on the table the user points at
  target:                                # where a cube goes, relative to another or pointed at
    - "(on top of | on | onto | upon | on to) <destination:desc>"
    - "(next to | beside | by | alongside | right next to) <relative:desc>"
  to_spot: ["{pointed_place}"]
  held: ["{held_cube}", "the <cube>"]
  user_from: [from me, from my hand, out of my hand]
  user_cube: ["the <cube> i am holding", the one i am holding, "the <cube> in my hand",
              "my <cube>", what i am holding, "the <cube> from my hand"]
  to_user: ["to me", "over to me", "to my hand", "into my hand", "back to me"]
  pick_verb: [pick up, lift, lift up, grab, grasp, take, get, fetch, pick]
  put_verb: [put, place, set, move, drop, lay, stack, put down, set down, position]
  give_verb: [give, hand, pass, bring]

operations:                              # the paper's 4 basic and 3 complex operations (5.3.3)
  pick: {source: table, destination: gripper}
  take: {source: user, destination: gripper}
  place: {source: gripper, destination: table}
  give: {source: gripper, destination: user}
  pick_place: {source: table, destination: table}
  take_place: {source: user, destination: table}
  pick_give: {source: table, destination: user}

intents:
  # -- the 14 cube operations (5.7.4): 7 by speech alone, 7 with a pointing gesture -----
  pick:
    operation: pick
    templates:
      - "[<polite>] <pick_verb> <source:desc> [up] [<thanks>]"
      - "[<polite>] pick <source:desc> up [<thanks>]"
      - "i (want | need) <source:desc> in your gripper"
      - "[<polite>] grab <source:desc> from the table"
  pick_spot:
    operation: pick
    pointing: source
    templates:
      - "[<polite>] <pick_verb> <source:pointed> [up] [<thanks>]"
      - "[<polite>] pick <source:pointed> up [<thanks>]"
  take:
    operation: take
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> [<thanks>]"
      - "[<polite>] take <source:user_cube> [<thanks>]"
      - "[<polite>] (grab | get | take) <source:user_cube> from me"
      - "here (take it | take this | you go take it)"
      - "[<polite>] (take | receive) the <cube> i am giving you"
  place:
    operation: place
    templates:
      - "[<polite>] <put_verb> <source:held> <target> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <target> [<thanks>]"
  place_spot:
    operation: place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:held> <destination:to_spot> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <destination:to_spot> [<thanks>]"
      - "[<polite>] (drop | place | put) <source:held> <destination:to_spot>"
  give:
    operation: give
    templates:
      - "[<polite>] <give_verb> me <source:held> [<thanks>]"
      - "[<polite>] <give_verb> <source:held> <to_user> [<thanks>]"
      - "[<polite>] hand <source:held> over [<thanks>]"
      - "[<polite>] give me the <cube> [<thanks>]"   # ambiguous (5.7.4): held or pointed at
      - "i (want | would like) <source:held> back"
  pick_give:
    operation: pick_give
    templates:
      - "[<polite>] <give_verb> me <source:desc> [<thanks>]"
      - "[<polite>] <give_verb> <source:desc> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass | bring) it <to_user>"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass) me it"
      - "(can | could | may) i (have | get) <source:desc> [please]"
      - "i (want | need | would like) <source:desc> [please]"
  pick_give_spot:
    operation: pick_give
    pointing: source
    templates:
      - "[<polite>] <give_verb> me <source:pointed> [<thanks>]"
      - "[<polite>] <give_verb> <source:pointed> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (give | hand | pass | bring) it <to_user>"
      - "(can | could | may) i (have | get) <source:pointed> [please]"
      - "i (want | need | would like) <source:pointed> [please]"
  pick_place:
    operation: pick_place
    templates:
      - "[<polite>] <put_verb> <source:desc> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] move <source:desc> (over | across) <target>"
  pick_place_to_spot:
    operation: pick_place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:desc> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] move <source:desc> over <destination:to_spot>"
  pick_place_from_spot:
    operation: pick_place
    pointing: source
    templates:
      - "[<polite>] <put_verb> <source:pointed> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | stack) it <target> [<thanks>]"
  pick_place_spots:
    operation: pick_place
    pointing: both
    templates:
      - "[<polite>] <put_verb> <source:pointed> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] move <source:pointed> over <destination:to_spot>"
  take_place:
    operation: take_place
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <target> [<thanks>]"
  take_place_spot:
    operation: take_place
    pointing: destination
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <destination:to_spot> [<thanks>]"

  # -- dialogue ------------------------------------------------------------------------
  yes:
    templates: ["yes", "yeah", "yep", "yes please", "sure", "correct", "right", "exactly",
                "that is right", "that is correct", "yes that one", "yes do it", "go ahead",
                "do it", "okay", "okay do it", "affirmative", "of course", "yes exactly",
                "yes that is right", "that is the one", "please do", "absolutely", "fine"]
  no:
    templates: ["no", "nope", "no thanks", "no thank you", "wrong", "that is wrong",
                "not that one", "no not that one", "that is not right", "incorrect",
                "no the other one", "negative", "not really", "no it is not", "nah",
                "no that is wrong", "no i did not say that"]
  stop:
    templates: ["stop", "stop it", "stop now", "halt", "freeze", "stop the robot",
                "stop moving", "wait stop", "emergency stop", "hold on", "stop right there",
                "stop stop", "do not move", "pause"]
  cancel:
    templates: ["cancel", "cancel that", "cancel it", "never mind", "forget it", "abort",
                "forget that", "cancel the command", "do not do that", "skip it",
                "leave it", "nothing", "cancel please", "scratch that", "undo that"]
  repeat:
    templates: ["repeat", "repeat that", "repeat please", "say that again", "what did you say",
                "pardon", "pardon me", "sorry what", "come again", "could you repeat that",
                "please repeat", "say it again", "what was that", "i did not understand you",
                "can you say that again"]
  help:
    templates: ["help", "help me", "i need help", "what can i say", "what can you do",
                "how does this work", "what do i do now", "show me the commands",
                "what are the commands", "how do i use this", "please help", "i am lost",
                "how do i move a <cube>", "explain how this works", "what should i say"]
  greet:
    templates: ["hello", "hi", "hey", "hello there", "hi there", "good morning", "good afternoon",
                "good evening", "hello robot", "hi robot", "nice to meet you", "greetings",
                "howdy", "good day", "hey there", "how are you"]
  logout:
    templates: ["log out", "log me out", "sign out", "sign me out", "logout", "goodbye",
                "bye", "bye bye", "see you", "see you later", "i am done", "i am finished",
                "that is all", "i am leaving", "end the session", "we are done", "good bye",
                "that is it for today", "thanks bye"]

  # -- out of domain: trains the understanding to say `unknown` ------------------------
  unknown:
    unknown: true
    templates:
      - "what is the weather like today"
      - "i had pasta for lunch"
      - "the meeting starts at three"
      - "did you see the game last night"
      - "my phone is almost out of battery"
      - "where did i leave my keys"
      - "this coffee is really hot"
      - "we should paint the wall blue"
      - "the train was late again"
      - "i think it is going to rain"
      - "can you tell me a joke"
      - "what time is it"
      - "turn on the lights"
      - "play some music"
      - "call my mother"
      - "how old are you"
      - "open the window"
      - "i like the colour green"
      - "the printer is broken"
      - "let us have a coffee break"
      - "who won the election"
      - "send an email to my boss"
      - "the cat is sleeping on the sofa"
      - "my name is peter"
      - "how far is the station"
      - "the soup needs more salt"
      - "i forgot my password"
      - "we need more paper"
      - "is this seat taken"
      - "the car will not start"
      - "um"
      - "uh"
      - "hmm"
      - "oh"
      - "the"
      - "and then"
      - "so anyway"
      - "well you know"
      - "i mean"
      - "let me think"

# The phrases that wake the assistant (plugin config `wake.phrase` picks one).
wake_phrases: [hey rosa, okay rosa, hello rosa, hey robot]
