# samples/eca_demo/make_bank.cmake — makes the sample's bank with the evolver in batch
# mode: for each emotion, seeded runs of the `mien` strategy rated by simulated
# discerning designers (threshold THRESHOLD), with head and eye turns locked (they read as glances,
# not expressions), each converged run adding its 3 best mutually distinct
# variants rated 6 or more, until the emotion has at least MIN variants. Deterministic: the same
# evolver gives the same bank.
#   cmake -DEVOLVER=<mien-evolver> -DOUT=<bank> -DWORK=<scratch dir> [-DMIN=5] -P make_bank.cmake
if(NOT THRESHOLD)
  set(THRESHOLD 8)
endif()
if(NOT MIN)
  set(MIN 5)
endif()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(tmp "${WORK}/bank.mienbank")
foreach(emotion happiness sadness anger fear surprise disgust)
  set(have 0)
  foreach(seed RANGE 1 40)
    if(have GREATER_EQUAL MIN)
      break()
    endif()
    execute_process(
      COMMAND "${EVOLVER}" run --emotion ${emotion} --strategy mien --rater discerning:seed=${seed},threshold=${THRESHOLD} --seed ${seed}
              --lock AU51,AU52,AU61,AU62,AU63,AU64
              --project "${WORK}/${emotion}.db" --bank "${tmp}" --top-k 3 --min-rating 6
      RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "mien-evolver run (${emotion}, seed ${seed}) failed: ${err}")
    endif()
    string(REGEX MATCHALL "added [^ ]+ to" added "${out}")
    list(LENGTH added n)
    math(EXPR have "${have} + ${n}")
  endforeach()
  if(have LESS 2)
    message(FATAL_ERROR "only ${have} ${emotion} variants after 40 runs")
  endif()
  message(STATUS "eca bank: ${have} ${emotion} variants")
endforeach()
file(RENAME "${tmp}" "${OUT}")
