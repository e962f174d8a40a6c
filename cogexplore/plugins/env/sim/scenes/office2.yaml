# Office 2 (paper Table 1: 1450 m²; tasks OC "find the office chair", CT "find the coffee table").
# A 40 m x 25 m office building with a fenced garden (22 m x 25 m) on its east side that the robot
# can wander into through two doors. Plain chairs, armchairs and stools are look-alikes of the
# one executive office chair; tables, benches and a picnic table are look-alikes of the lounge's
# coffee table, which is visible from the garden through the lounge's glass wall but reachable
# only from inside.
name: office2
description: Large office building with an open-plan office, lounge, meeting rooms and a garden.
defaults: {wall_height: 3.2, wall_thickness: 0.15, door_width: 1.2, door_height: 2.1}
rooms:
  - {id: corridor, type: hallway, rect: [0, 11, 40, 13.5], name: main corridor}
  - {id: lobby, type: lobby, rect: [0, 0, 10, 11]}
  - {id: open_office, type: office, rect: [10, 0, 22, 11], name: open-plan office}
  - {id: meeting, type: conference, rect: [22, 0, 30, 11], name: meeting room}
  - {id: kitchen, type: kitchen, rect: [30, 0, 35, 11]}
  - {id: storage, type: storage, rect: [35, 0, 40, 5.5]}
  - {id: bathroom, type: bathroom, rect: [35, 5.5, 40, 11]}
  - {id: office_w1, type: office, rect: [0, 13.5, 6, 25], name: office 201}
  - {id: office_w2, type: office, rect: [6, 13.5, 12, 25], name: office 202}
  - {id: library, type: library, rect: [12, 13.5, 19, 25], name: reading room}
  - {id: conference, type: conference, rect: [19, 13.5, 27, 25], name: board room}
  - {id: exec_office, type: office, rect: [27, 13.5, 33, 25], name: executive office}
  - {id: lounge, type: lounge, rect: [33, 13.5, 40, 25]}
  - {id: garden, type: outdoor, rect: [40, 0, 62, 25]}
doors:
  - {at: [5, 11], width: 2.4, height: null}      # lobby opens onto the corridor
  - {at: [16, 11], width: 1.6}
  - {at: [26, 11]}
  - {at: [32.5, 11]}
  - {at: [37.5, 11], width: 1.0}
  - {at: [35, 2.75]}                             # kitchen -> storage
  - {at: [3, 13.5]}
  - {at: [9, 13.5]}
  - {at: [15.5, 13.5]}
  - {at: [23, 13.5]}
  - {at: [30, 13.5]}
  - {at: [34.5, 13.5]}
  - {at: [40, 12.25], width: 1.8}                # corridor -> garden
  - {at: [40, 3.0], width: 1.4}                  # storage -> garden (service door)
windows:
  - {at: [40, 19.5], width: 8.0, sill: 0.0}      # lounge glass wall onto the garden
  - {at: [5, 0], width: 6.0, sill: 0.0}          # lobby glass front
  - {at: [16, 0], width: 8.0, sill: 0.9}
  - {at: [26, 0], width: 5.0, sill: 0.9}
  - {at: [23, 25], width: 5.0, sill: 0.9}
  - {at: [30, 25], width: 3.0, sill: 0.9}
  - {at: [23, 11], width: 4.0, sill: 0.0}        # meeting room glass to corridor
objects:
  # --- targets ---
  - {id: exec_chair, class: office chair, at: [30.0, 22.6]}
  - {id: lounge_coffee_table, class: coffee table, at: [36.5, 19.5], yaw_deg: 90}
  # --- executive office ---
  - {id: exec_desk, class: desk, at: [30.0, 23.6], size: [1.8, 0.8, 0.75]}
  - {id: exec_laptop, class: laptop, on: exec_desk}
  - {id: exec_shelf, class: bookshelf, at: [32.75, 19.0], yaw_deg: 90}
  - {id: exec_plant, class: plant, at: [27.5, 24.4]}
  - {id: exec_guest1, class: chair, at: [29.2, 21.0]}
  - {id: exec_guest2, class: chair, at: [30.8, 21.0]}
  # --- lounge ---
  - {id: lounge_sofa1, class: sofa, at: [38.0, 19.5], yaw_deg: 90}
  - {id: lounge_sofa2, class: sofa, at: [36.5, 24.4]}
  - {id: lounge_arm1, class: armchair, at: [35.0, 18.0]}
  - {id: lounge_arm2, class: armchair, at: [35.0, 21.0]}
  - {id: lounge_tv, class: tv, at: [33.1, 20.0], on: wall}
  - {id: lounge_plant1, class: plant, at: [39.4, 14.1]}
  - {id: lounge_plant2, class: plant, at: [33.6, 24.4]}
  # --- lobby ---
  - {id: reception, class: reception desk, at: [5.0, 5.5]}
  - {id: reception_chair, class: chair, at: [5.0, 6.5]}
  - {id: lobby_bench, class: bench, at: [1.0, 5.0], yaw_deg: 90}
  - {id: lobby_sofa, class: sofa, at: [9.4, 5.0], yaw_deg: 90}
  - {id: lobby_side_table, class: table, at: [8.0, 2.0], size: [0.9, 0.9, 0.6]}
  - {id: lobby_plant1, class: plant, at: [0.6, 10.3]}
  - {id: lobby_plant2, class: plant, at: [9.4, 0.6]}
  - {id: lobby_fe, class: fire extinguisher, at: [0.1, 8.0], on: wall}
  # --- open office: plain chairs at desks ---
  - {id: oo_desk1, class: desk, at: [12.5, 2.5]}
  - {id: oo_chair1, class: chair, at: [12.5, 3.4]}
  - {id: oo_desk2, class: desk, at: [15.5, 2.5]}
  - {id: oo_chair2, class: chair, at: [15.5, 3.4]}
  - {id: oo_desk3, class: desk, at: [18.5, 2.5]}
  - {id: oo_chair3, class: chair, at: [18.5, 3.4]}
  - {id: oo_desk4, class: desk, at: [12.5, 7.0]}
  - {id: oo_stool4, class: stool, at: [12.5, 6.1]}
  - {id: oo_desk5, class: desk, at: [15.5, 7.0]}
  - {id: oo_chair5, class: chair, at: [15.5, 6.1]}
  - {id: oo_desk6, class: desk, at: [18.5, 7.0]}
  - {id: oo_chair6, class: chair, at: [18.5, 6.1]}
  - {id: oo_monitor1, class: monitor, on: oo_desk1}
  - {id: oo_monitor5, class: monitor, on: oo_desk5}
  - {id: oo_cabinet, class: filing cabinet, at: [21.6, 5.0], yaw_deg: 90}
  - {id: oo_printer_stand, class: cabinet, at: [21.5, 9.5], yaw_deg: 90}
  - {id: oo_printer, class: printer, on: oo_printer_stand}
  - {id: oo_plant, class: plant, at: [10.6, 10.4]}
  # --- meeting room ---
  - {id: meet_table, class: table, at: [26.0, 5.0], size: [3.0, 1.4, 0.75]}
  - {id: meet_chair1, class: chair, at: [25.0, 3.8]}
  - {id: meet_chair2, class: chair, at: [27.0, 3.8]}
  - {id: meet_chair3, class: chair, at: [25.0, 6.2]}
  - {id: meet_chair4, class: chair, at: [27.0, 6.2]}
  - {id: meet_screen, class: projector screen, at: [29.9, 5.0], on: wall}
  # --- kitchen / storage / bathroom ---
  - {id: counter, class: counter, at: [32.5, 0.4]}
  - {id: coffee_machine, class: coffee machine, on: counter}
  - {id: fridge, class: refrigerator, at: [34.5, 8.0], yaw_deg: 90}
  - {id: kitchen_table, class: table, at: [32.5, 5.0], size: [1.2, 0.8, 0.75]}
  - {id: kitchen_chair, class: chair, at: [32.5, 4.1]}
  - {id: kitchen_bin, class: red bin, at: [30.5, 10.4]}
  - {id: storage_cab, class: cabinet, at: [37.5, 0.4]}
  - {id: storage_chair, class: chair, at: [39.0, 5.0]}
  - {id: toilet, class: toilet, at: [39.5, 10.4], yaw_deg: 90}
  - {id: sink, class: sink, at: [36.0, 10.6]}
  # --- north-west offices ---
  - {id: w1_desk, class: desk, at: [3.0, 23.5]}
  - {id: w1_chair, class: chair, at: [3.0, 22.6]}
  - {id: w1_cabinet, class: filing cabinet, at: [0.4, 17.0], yaw_deg: 90}
  - {id: w2_desk, class: desk, at: [9.0, 23.5]}
  - {id: w2_stool, class: stool, at: [9.0, 22.6]}
  - {id: w2_shelf, class: bookshelf, at: [11.75, 18.0], yaw_deg: 90}
  # --- reading room ---
  - {id: lib_shelf1, class: bookshelf, at: [12.3, 22.0], yaw_deg: 90}
  - {id: lib_shelf2, class: bookshelf, at: [14.0, 24.75]}
  - {id: lib_shelf3, class: bookshelf, at: [16.0, 24.75]}
  - {id: lib_table, class: table, at: [16.0, 19.0]}
  - {id: lib_chair1, class: chair, at: [15.5, 18.1]}
  - {id: lib_chair2, class: chair, at: [16.5, 19.9]}
  - {id: lib_book, class: book, on: lib_table}
  # --- board room ---
  - {id: board_table, class: table, at: [23.0, 19.5], size: [4.0, 1.6, 0.75]}
  - {id: board_chair1, class: armchair, at: [21.5, 17.8]}
  - {id: board_chair2, class: armchair, at: [24.5, 17.8]}
  - {id: board_chair3, class: armchair, at: [21.5, 21.2]}
  - {id: board_chair4, class: armchair, at: [24.5, 21.2]}
  - {id: board_whiteboard, class: whiteboard, at: [26.9, 19.5], on: wall}
  # --- corridor ---
  - {id: corr_fe, class: fire extinguisher, at: [20.0, 11.1], on: wall}
  - {id: corr_bin, class: red bin, at: [28.0, 13.15]}
  - {id: corr_plant, class: plant, at: [39.4, 13.0]}
  - {id: corr_fountain, class: water fountain, at: [12.0, 11.25]}
  - {id: corr_exit, class: exit sign, at: [39.9, 12.25], on: wall}
  # --- garden ---
  - {id: tree1, class: tree, at: [45.0, 5.0]}
  - {id: tree2, class: tree, at: [52.0, 9.0]}
  - {id: tree3, class: tree, at: [56.0, 20.0]}
  - {id: tree4, class: tree, at: [47.0, 21.0]}
  - {id: tree5, class: tree, at: [57.0, 3.0]}
  - {id: bench1, class: bench, at: [44.0, 15.0], yaw_deg: 90}
  - {id: bench2, class: bench, at: [52.0, 24.5]}
  - {id: picnic1, class: picnic table, at: [50.0, 16.0]}
  - {id: picnic2, class: picnic table, at: [54.0, 14.0]}
  - {id: garden_bin, class: trash can, at: [42.0, 10.0]}
  - {id: garden_plant, class: plant, at: [61.4, 12.0]}
