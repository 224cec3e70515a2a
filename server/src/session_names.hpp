#pragma once
// The server speaks the session library's vocabulary (the protocol's messages, the session log)
// in almost every file; these declarations name it once for all of them.

#include "cdp/session/export_command.hpp"
#include "cdp/session/protocol.hpp"
#include "cdp/session/session_log.hpp"

namespace cdp::server {

using session::ActionInput;
using session::apply_seeker_settings;
using session::Breakpoint;
using session::Breakpoints;
using session::BreakWhen;
using session::cdp_map_message;
using session::ClientMessage;
using session::Control;
using session::control_name;
using session::ControlCommand;
using session::end_message;
using session::error_message;
using session::ErrorCode;
using session::export_command;
using session::Hello;
using session::hider_kind_name;
using session::HiderKind;
using session::InspectMessage;
using session::kProtocolVersion;
using session::map_layout;
using session::map_summary_json;
using session::map_symbol;
using session::MapLayout;
using session::parse_client_message;
using session::parse_room_request;
using session::Parsed;
using session::Ping;
using session::plan_view;
using session::PlanView;
using session::pong_message;
using session::ProtocolError;
using session::Question;
using session::QuestionKind;
using session::Role;
using session::role_name;
using session::RoomInfo;
using session::RoomListing;
using session::RoomRequest;
using session::seeker_settings_of;
using session::SeekerSettings;
using session::SessionInfo;
using session::SessionLog;
using session::StateMessage;
using session::StepRecord;
using session::to_json;
using session::WelcomeMessage;

}  // namespace cdp::server
