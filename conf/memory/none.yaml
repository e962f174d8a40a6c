# No memory: the selector sees no past decisions.
name: none
