# Office 1 (paper Table 1: 572 m²; tasks FE1, FE2, FE3 "find the fire extinguisher").
# A 30 m x 21.5 m single-storey office: one east-west corridor, rooms on both sides.
# Fire extinguishers hang by the east exit of the corridor and inside the kitchen door; red bins,
# a fire alarm and a red vending machine are look-alikes a noisy detector can confuse with them.
name: office1
description: Small office floor with a central corridor, lobby, open offices, kitchen and lounge.
defaults: {wall_height: 3.0, wall_thickness: 0.15, door_width: 1.2, door_height: 2.1}
rooms:
  - {id: corridor, type: hallway, rect: [0, 8, 30, 10.5], name: main corridor}
  - {id: lobby, type: lobby, rect: [0, 0, 8, 8]}
  - {id: office_101, type: office, rect: [8, 0, 14, 8], name: office 101}
  - {id: office_102, type: office, rect: [14, 0, 20, 8], name: office 102}
  - {id: office_103, type: office, rect: [20, 0, 25, 8], name: office 103}
  - {id: kitchen, type: kitchen, rect: [25, 0, 30, 8]}
  - {id: conference, type: conference, rect: [0, 10.5, 8, 21.5], name: conference room}
  - {id: office_104, type: office, rect: [8, 10.5, 13, 21.5], name: office 104}
  - {id: office_105, type: office, rect: [13, 10.5, 18, 21.5], name: office 105}
  - {id: lounge, type: lounge, rect: [18, 10.5, 24, 21.5]}
  - {id: bathroom, type: bathroom, rect: [24, 10.5, 27, 21.5]}
  - {id: storage, type: storage, rect: [27, 10.5, 30, 21.5]}
doors:
  - {at: [5.5, 8]}            # lobby -> corridor (wide, no lintel)
  - {at: [11, 8]}
  - {at: [17, 8]}
  - {at: [22.5, 8]}
  - {at: [26.5, 8]}           # kitchen
  - {at: [6.5, 10.5]}         # conference
  - {at: [10.5, 10.5]}
  - {at: [15.5, 10.5]}
  - {at: [21, 10.5], width: 2.0, height: null}   # lounge: open archway
  - {at: [25.5, 10.5], width: 1.0}
  - {at: [28.5, 10.5]}
  - {at: [8, 2.5]}            # lobby <-> office 101 connecting door
windows:
  - {at: [3.0, 10.5], width: 4.0, sill: 0.0}     # glass wall of the conference room
  - {at: [17.0, 0.0], width: 3.0, sill: 0.9}     # exterior windows
  - {at: [11.0, 0.0], width: 3.0, sill: 0.9}
  - {at: [2.0, 0.0], width: 3.0, sill: 0.0}      # lobby glass front
  - {at: [18.0, 15.5], width: 3.0, sill: 0.8}    # interior window office 105 <-> lounge
objects:
  # --- targets ---
  - {id: fe_exit, class: fire extinguisher, at: [29.9, 9], on: wall}
  - {id: fe_kitchen, class: fire extinguisher, at: [25.1, 6.6], on: wall}
  - {id: exit_sign_e, class: exit sign, at: [29.9, 9.9], on: wall}
  - {id: fire_alarm_c, class: fire alarm, at: [14.0, 10.4], on: wall}
  - {id: fire_alarm_l, class: fire alarm, at: [7.9, 7], on: wall}
  # --- distractors: red things ---
  - {id: red_bin_corridor, class: red bin, at: [12.5, 10.15]}
  - {id: red_bin_lobby, class: red bin, at: [7.6, 0.5]}
  - {id: red_bin_103, class: red bin, at: [24.6, 0.5]}
  - {id: vending, class: vending machine, at: [29.4, 4], yaw_deg: 90}
  # --- lobby ---
  - {id: reception, class: reception desk, at: [4.0, 4.8]}
  - {id: lobby_sofa, class: sofa, at: [1.2, 2.5], yaw_deg: 90}
  - {id: lobby_plant1, class: plant, at: [0.5, 7.4]}
  - {id: lobby_plant2, class: plant, at: [7.4, 7.4]}
  - {id: lobby_table, class: coffee table, at: [2.6, 2.5], yaw_deg: 90}
  - {id: lobby_monitor, class: monitor, on: reception}
  # --- office 101 ---
  - {id: desk_101a, class: desk, at: [10.5, 6.8]}
  - {id: chair_101a, class: office chair, at: [10.5, 5.9]}
  - {id: monitor_101a, class: monitor, on: desk_101a}
  - {id: desk_101b, class: desk, at: [12.3, 1]}
  - {id: chair_101b, class: office chair, at: [12.3, 1.9]}
  - {id: cabinet_101, class: filing cabinet, at: [13.6, 4], yaw_deg: 90}
  # --- office 102 ---
  - {id: desk_102a, class: desk, at: [15.5, 6.8]}
  - {id: chair_102a, class: office chair, at: [15.5, 5.9]}
  - {id: laptop_102a, class: laptop, on: desk_102a}
  - {id: desk_102b, class: desk, at: [18.5, 6.8]}
  - {id: chair_102b, class: office chair, at: [18.5, 5.9]}
  - {id: shelf_102, class: bookshelf, at: [17.0, 0.3]}
  - {id: printer_table, class: cabinet, at: [19.5, 2.5], yaw_deg: 90}
  - {id: printer, class: printer, on: printer_table}
  # --- office 103 ---
  - {id: desk_103, class: desk, at: [22.5, 1]}
  - {id: chair_103, class: office chair, at: [22.5, 1.9]}
  - {id: plant_103, class: plant, at: [24.5, 7.4]}
  - {id: whiteboard_103, class: whiteboard, at: [20.1, 4.5], on: wall}
  # --- kitchen ---
  - {id: counter_k, class: counter, at: [27.5, 0.4]}
  - {id: fridge, class: refrigerator, at: [29.5, 6.8], yaw_deg: 90}
  - {id: microwave, class: microwave, on: counter_k, at: [27.0, 0.4]}
  - {id: coffee_machine, class: coffee machine, on: counter_k, at: [28.2, 0.4]}
  - {id: kitchen_table, class: table, at: [27.0, 4]}
  - {id: kitchen_chair1, class: chair, at: [26.5, 3.1]}
  - {id: kitchen_chair2, class: chair, at: [27.5, 4.9]}
  - {id: kitchen_trash, class: trash can, at: [25.5, 0.5]}
  # --- conference ---
  - {id: conf_table, class: table, at: [4.0, 15.5], size: [3.0, 1.4, 0.75]}
  - {id: conf_chair1, class: office chair, at: [3.0, 14.3]}
  - {id: conf_chair2, class: office chair, at: [5.0, 14.3]}
  - {id: conf_chair3, class: office chair, at: [3.0, 16.7]}
  - {id: conf_chair4, class: office chair, at: [5.0, 16.7]}
  - {id: conf_screen, class: projector screen, at: [4.0, 21.4], on: wall}
  # --- office 104 / 105 ---
  - {id: desk_104, class: desk, at: [10.5, 20.5]}
  - {id: chair_104, class: office chair, at: [10.5, 18.1]}
  - {id: shelf_104, class: bookshelf, at: [12.75, 15], yaw_deg: 90}
  - {id: desk_105, class: desk, at: [15.5, 20.5]}
  - {id: chair_105, class: office chair, at: [15.5, 18.1]}
  - {id: plant_105, class: plant, at: [17.4, 11.1]}
  - {id: trash_105, class: trash can, at: [13.5, 21]}
  # --- lounge ---
  - {id: lounge_sofa, class: sofa, at: [21.0, 20.8]}
  - {id: lounge_table, class: coffee table, at: [21.0, 17.6]}
  - {id: lounge_armchair, class: armchair, at: [19.0, 17], yaw_deg: -90}
  - {id: lounge_tv, class: tv, at: [23.9, 16], on: wall}
  - {id: lounge_plant, class: plant, at: [18.5, 21]}
  # --- bathroom / storage ---
  - {id: toilet1, class: toilet, at: [25.5, 21]}
  - {id: sink1, class: sink, at: [26.6, 15], yaw_deg: 90}
  - {id: storage_cab1, class: cabinet, at: [29.6, 14], yaw_deg: 90}
  - {id: storage_cab2, class: cabinet, at: [29.6, 16], yaw_deg: 90}
  - {id: storage_shelf, class: bookshelf, at: [28.5, 21.2]}
