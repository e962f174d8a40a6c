# No language model. selector=llm and describer=vlm refuse to start without one; the rest use their
# offline behaviour (sim_vqa its fixed questions, the detector the task's labels, memory a template).
model: null
