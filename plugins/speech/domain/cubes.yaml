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
#   /0.3/ words      a JSGF weight that begins an alternative or a list item: how often the
#                    language model's sentences say it, against 1 for the others.  It never
#                    changes what is understood, and the NLU and the enrolment prompts use
#                    every wording alike.  The wordings marked 0.3 are the rarer ones, added so
#                    that people's own words are understood; at 1 they took so much of the
#                    language model that common commands were misheard more often without
#                    voice adaptation (benchmarks/RESULTS.md, speech).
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
              the one i am pointing at, "the <cube> i am pointing at", the one here, "the <cube> here",
              "/0.3/ (the one | the <cube>) i am <showing>", "/0.3/ (the one | the <cube>) (under | below) my finger",
              "/0.3/ (the one | the <cube>) my finger is (on | at)"]
  pointed_place:                         # a place the user points at: position "spot"
    position: spot
    phrases: [here, there, over here, over there, right here, right there, where i am pointing,
              where i point, "(on | onto | to | at | in) (this | that) (spot | position | place | field | square | location)",
              "/0.3/ where my finger is", "/0.3/ where i am <showing>", "/0.3/ (right | just) where i am <showing>",
              "/0.3/ wherever i point", "/0.3/ (to | at | on | in) the (spot | position | place | square) i am <showing>",
              "/0.3/ (to | at | on | in) the (spot | position | place | square) i (point to | point at | show you)"]
  held_cube:                             # the cube in the robot's gripper: [0, 0, -1]
    position: gripper
    phrases: [it, "the <cube> you are holding", "the <cube> in your hand",
              "the <cube> in your gripper", what you are holding, the one you are holding,
              "your <cube>", the one in your gripper, /0.3/ what you have, /0.3/ what you have got,
              "/0.3/ the <cube> you have [got]", "/0.3/ (what | the <cube>) you are carrying", "/0.3/ the one you have [got]",
              "/0.3/ the thing (in | inside) your (hand | gripper | claw)", "/0.3/ what is in your (hand | gripper)"]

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
           would you please, i want you to, i would like you to, now, okay, robot, /0.3/ i need you to,
           /0.3/ go and, /0.3/ go on and, /0.3/ just, /0.3/ kindly, "/0.3/ (could | can | would) you just", /0.3/ okay now, /0.3/ so]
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
    - "/0.3/ the [{color}] <cube> (labelled | labeled | with the letter | marked with) {letter}"
    - "/0.3/ the [{color}] <cube> (with | that has) (a | an | the) {letter} on it"
    - "/0.3/ the letter {letter}"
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
  user_from: [from me, from my hand, out of my hand, /0.3/ off me, /0.3/ off my hands, /0.3/ out of my fingers,
              /0.3/ from my fingers]
  user_cube: ["the <cube> i am holding", the one i am holding, "the <cube> in my hand",
              "my <cube>", what i am holding, "the <cube> from my hand", /0.3/ what is in my hand,
              "/0.3/ the one in my hand", "/0.3/ the <cube> i am (giving | handing | passing) you",
              "/0.3/ what i am (giving | handing | passing) you"]
  to_user: ["to me", "over to me", "to my hand", "into my hand", "back to me", "/0.3/ in my hand",
            "/0.3/ my way", "/0.3/ over here to me", "/0.3/ back"]
  showing: [pointing at, pointing to, showing you, showing, indicating, touching]
  pick_verb: [pick up, lift, lift up, grab, grasp, take, get, fetch, pick, /0.3/ hold, /0.3/ grip, /0.3/ raise,
              /0.3/ take hold of, /0.3/ get hold of, /0.3/ grab hold of, /0.3/ collect, /0.3/ picking up, /0.3/ lifting, /0.3/ grabbing]
  put_verb: [put, place, set, move, drop, lay, stack, put down, set down, position, /0.3/ lower, /0.3/ release,
             /0.3/ let go of, /0.3/ pile, /0.3/ lay down, /0.3/ putting, /0.3/ placing, /0.3/ setting]
  move_verb: [move, /0.3/ shift, /0.3/ slide, /0.3/ carry, /0.3/ relocate, /0.3/ transfer, /0.3/ bring, /0.3/ moving, /0.3/ shifting]
  give_verb: [give, hand, pass, bring, /0.3/ hand over, /0.3/ pass over, /0.3/ giving, /0.3/ handing, /0.3/ passing]
  want: [i want, i would like, i need, i would love, i wish]
  moved: [put, placed, moved, stacked, set, put down]
  goes: [goes, should go, can go, must go, belongs, needs to go]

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
      - "/0.3/ [<polite>] <pick_verb> <source:desc> (off | from) the table [<thanks>]"
      - "/0.3/ <source:desc> [<polite>] (pick | lift) it up [<thanks>]"
      - "/0.3/ [<polite>] <pick_verb> <source:desc> and hold (it | onto it) [<thanks>]"
      - "/0.3/ [<polite>] <pick_verb> <source:desc> (into the air | up high)"
      - "/0.3/ would you mind (picking up | lifting | grabbing) <source:desc> [<thanks>]"
  pick_spot:
    operation: pick
    pointing: source
    templates:
      - "[<polite>] <pick_verb> <source:pointed> [up] [<thanks>]"
      - "[<polite>] pick <source:pointed> up [<thanks>]"
      - "/0.3/ <source:pointed> [<polite>] (pick | lift) it up [<thanks>]"
      - "/0.3/ would you mind (picking up | lifting | grabbing) <source:pointed> [<thanks>]"
  take:
    operation: take
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> [<thanks>]"
      - "[<polite>] take <source:user_cube> [<thanks>]"
      - "[<polite>] (grab | get | take) <source:user_cube> from me"
      - "here (take it | take this | you go take it)"
      - "[<polite>] (take | receive) the <cube> i am giving you"
      - "/0.3/ [here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (take | grab) it"
      - "/0.3/ here you (go | are) [please] take (it | this | this <cube>) [<source:user_from>]"
      - "/0.3/ [<polite>] (accept | receive) <source:user_cube> [<thanks>]"
      - "/0.3/ [<polite>] take this off my hands [<thanks>]"
      - "/0.3/ here is a <cube> [please] take it"
  place:
    operation: place
    templates:
      - "[<polite>] <put_verb> <source:held> <target> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <target> [<thanks>]"
      - "/0.3/ [<polite>] (put down | set down | drop | lower | release) <target> [<thanks>]"
      - "/0.3/ [<polite>] (let go of | release) <source:held> <target> [<thanks>]"
  place_spot:
    operation: place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:held> <destination:to_spot> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <destination:to_spot> [<thanks>]"
      - "[<polite>] (drop | place | put) <source:held> <destination:to_spot>"
      - "/0.3/ [<polite>] (put down | set down | drop | lower | release) <destination:to_spot> [<thanks>]"
      - "/0.3/ [<polite>] (let go of | release) <source:held> <destination:to_spot> [<thanks>]"
  give:
    operation: give
    templates:
      - "[<polite>] <give_verb> me <source:held> [<thanks>]"
      - "[<polite>] <give_verb> <source:held> <to_user> [<thanks>]"
      - "[<polite>] hand <source:held> over [<thanks>]"
      - "[<polite>] give me the <cube> [<thanks>]"   # ambiguous (5.7.4): held or pointed at
      - "i (want | would like) <source:held> back"
      - "/0.3/ [<polite>] let me have <source:held> [<thanks>]"
      - "/0.3/ (can | could | may) i (have | get) <source:held> [back] [please]"
      - "/0.3/ <want> to have <source:held> [back]"
      - "/0.3/ [<polite>] (release | drop) <source:held> into my hand"
  pick_give:
    operation: pick_give
    templates:
      - "[<polite>] <give_verb> me <source:desc> [<thanks>]"
      - "[<polite>] <give_verb> <source:desc> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass | bring) it <to_user>"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass) me it"
      - "(can | could | may) i (have | get) <source:desc> [please]"
      - "i (want | need | would like) <source:desc> [please]"
      - "/0.3/ [<polite>] let me have <source:desc> [<thanks>]"
      - "/0.3/ <want> to (have | hold) <source:desc> [please]"
      - "/0.3/ [<polite>] (fetch | get | bring) me <source:desc> [<thanks>]"
      - "/0.3/ [<polite>] <pick_verb> <source:desc> and (put | place | drop) it <to_user> [<thanks>]"
  pick_give_spot:
    operation: pick_give
    pointing: source
    templates:
      - "[<polite>] <give_verb> me <source:pointed> [<thanks>]"
      - "[<polite>] <give_verb> <source:pointed> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (give | hand | pass | bring) it <to_user>"
      - "(can | could | may) i (have | get) <source:pointed> [please]"
      - "i (want | need | would like) <source:pointed> [please]"
      - "/0.3/ [<polite>] let me have <source:pointed> [<thanks>]"
      - "/0.3/ <want> to (have | hold) <source:pointed> [please]"
      - "/0.3/ [<polite>] (fetch | get | bring) me <source:pointed> [<thanks>]"
      - "/0.3/ [<polite>] <pick_verb> <source:pointed> and (put | place | drop) it <to_user> [<thanks>]"
  pick_place:
    operation: pick_place
    templates:
      - "[<polite>] <put_verb> <source:desc> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <move_verb> <source:desc> [over | across] <target> [<thanks>]"
      - "/0.3/ <want> <source:desc> <moved> <target> [please]"
      - "/0.3/ <source:desc> <goes> <target>"
      - "[<polite>] <move_verb> <source:desc> so (it is | it sits | that it is) <target>"
  pick_place_to_spot:
    operation: pick_place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:desc> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <move_verb> <source:desc> [over] <destination:to_spot> [<thanks>]"
      - "/0.3/ <want> <source:desc> <moved> <destination:to_spot> [please]"
      - "/0.3/ <source:desc> <goes> <destination:to_spot>"
      - "/0.3/ [<polite>] <pick_verb> <source:desc> and leave it <destination:to_spot>"
  pick_place_from_spot:
    operation: pick_place
    pointing: source
    templates:
      - "[<polite>] <put_verb> <source:pointed> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | stack) it <target> [<thanks>]"
      - "/0.3/ [<polite>] <move_verb> <source:pointed> [over | across] <target> [<thanks>]"
      - "/0.3/ <want> <source:pointed> <moved> <target> [please]"
      - "/0.3/ <source:pointed> <goes> <target>"
      - "/0.3/ [<polite>] <move_verb> <source:pointed> so (it is | it sits | that it is) <target>"
  pick_place_spots:
    operation: pick_place
    pointing: both
    templates:
      - "[<polite>] <put_verb> <source:pointed> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <move_verb> <source:pointed> [over] <destination:to_spot> [<thanks>]"
      - "/0.3/ <want> <source:pointed> <moved> <destination:to_spot> [please]"
      - "/0.3/ <source:pointed> <goes> <destination:to_spot>"
  take_place:
    operation: take_place
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <target> [<thanks>]"
      - "/0.3/ [here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (put | place | set | stack) it <target>"
      - "/0.3/ here is a <cube> [please] (put | place | set | stack) it <target>"
      - "/0.3/ here [you go] take (it | this) and (put | place | set | stack) it <target>"
      - "/0.3/ <source:user_cube> <goes> <target>"
  take_place_spot:
    operation: take_place
    pointing: destination
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <destination:to_spot> [<thanks>]"
      - "/0.3/ [here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (put | place | set | drop) it <destination:to_spot>"
      - "/0.3/ here is a <cube> [please] (put | place | set | drop) it <destination:to_spot>"
      - "/0.3/ here [you go] take (it | this) and (put | place | set | drop) it <destination:to_spot>"
      - "/0.3/ <source:user_cube> <goes> <destination:to_spot>"

  # -- dialogue ------------------------------------------------------------------------
  yes:
    templates: ["yes", "yeah", "yep", "yes please", "sure", "correct", "right", "exactly",
                "that is right", "that is correct", "yes that one", "yes do it", "go ahead",
                "do it", "okay", "okay do it", "affirmative", "of course", "yes exactly",
                "yes that is right", "that is the one", "please do", "absolutely", "fine",
                "/0.3/ yup", "/0.3/ sure thing", "/0.3/ definitely", "/0.3/ go for it", "/0.3/ yes go for it", "/0.3/ sounds good",
                "/0.3/ that sounds good", "/0.3/ that is what i meant", "/0.3/ yes that is what i meant", "/0.3/ all right",
                "/0.3/ alright", "/0.3/ perfect", "/0.3/ yes indeed", "/0.3/ certainly"]
  no:
    templates: ["no", "nope", "no thanks", "no thank you", "wrong", "that is wrong",
                "not that one", "no not that one", "that is not right", "incorrect",
                "no the other one", "negative", "not really", "no it is not", "nah",
                "no that is wrong", "no i did not say that", "/0.3/ not at all", "/0.3/ no way", "/0.3/ definitely not",
                "/0.3/ that is not what i meant", "/0.3/ no that is not what i meant", "/0.3/ not the one i wanted",
                "/0.3/ that is not the one", "/0.3/ no no", "/0.3/ wrong one", "/0.3/ not quite"]
  stop:
    templates: ["stop", "stop it", "stop now", "halt", "freeze", "stop the robot",
                "stop moving", "wait stop", "emergency stop", "hold on", "stop right there",
                "stop stop", "do not move", "pause", "/0.3/ stop everything", "/0.3/ whoa", "/0.3/ whoa stop",
                "/0.3/ hold it", "/0.3/ do not move any further", "/0.3/ stop immediately", "/0.3/ wait"]
  cancel:
    templates: ["cancel", "cancel that", "cancel it", "never mind", "forget it", "abort",
                "forget that", "cancel the command", "do not do that", "skip it",
                "leave it", "nothing", "cancel please", "scratch that", "undo that", "/0.3/ call it off",
                "/0.3/ forget about that", "/0.3/ forget what i said", "/0.3/ i changed my mind",
                "/0.3/ i have changed my mind", "/0.3/ do not bother", "/0.3/ drop it", "/0.3/ never mind that"]
  repeat:
    templates: ["repeat", "repeat that", "repeat please", "say that again", "what did you say",
                "pardon", "pardon me", "sorry what", "come again", "could you repeat that",
                "please repeat", "say it again", "what was that", "i did not understand you",
                "can you say that again", "/0.3/ once more", "/0.3/ one more time", "/0.3/ say it once more",
                "/0.3/ say that one more time", "/0.3/ i missed that", "/0.3/ sorry i missed that", "/0.3/ what was that again",
                "/0.3/ again please", "/0.3/ i did not hear you", "/0.3/ i did not catch that"]
  help:
    templates: ["help", "help me", "i need help", "what can i say", "what can you do",
                "how does this work", "what do i do now", "show me the commands",
                "what are the commands", "how do i use this", "please help", "i am lost",
                "how do i move a <cube>", "explain how this works", "what should i say",
                "/0.3/ what commands do you understand", "/0.3/ i do not know what to say", "/0.3/ give me some help",
                "/0.3/ can you help me", "/0.3/ how do i talk to you", "/0.3/ what am i supposed to say",
                "/0.3/ i do not understand", "/0.3/ what do you understand"]
  greet:
    templates: ["hello", "hi", "hey", "hello there", "hi there", "good morning", "good afternoon",
                "good evening", "hello robot", "hi robot", "nice to meet you", "greetings",
                "howdy", "good day", "hey there", "how are you", "/0.3/ how are you doing",
                "/0.3/ good to see you", "/0.3/ nice to see you", "/0.3/ hi how are you",
                "/0.3/ good morning to you", "/0.3/ morning"]
  logout:
    templates: ["log out", "log me out", "sign out", "sign me out", "logout", "goodbye",
                "bye", "bye bye", "see you", "see you later", "i am done", "i am finished",
                "that is all", "i am leaving", "end the session", "we are done", "good bye",
                "that is it for today", "thanks bye", "/0.3/ bye for now", "/0.3/ sign off", "/0.3/ end my session",
                "/0.3/ i have to go", "/0.3/ time to go", "/0.3/ i am done for today", "/0.3/ goodbye robot",
                "/0.3/ that is all for today", "/0.3/ please log me out"]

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
